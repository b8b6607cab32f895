"""The records of a results folder of `mvnplan bench` (runs.jsonl), shared by the table scripts."""
import json


def load_runs(folder):
    """Every record of FOLDER/runs.jsonl, in order."""
    return [json.loads(line) for line in open(f"{folder}/runs.jsonl")]


def best_lengths(runs):
    """(map, query) -> the shortest successful path any planner found, references left out."""
    best = {}
    for r in runs:
        if r["success"] and r["length_m"] and not r["reference"]:
            key = (r["map"], r["query"])
            best[key] = min(best.get(key, float("inf")), r["length_m"])
    return best
