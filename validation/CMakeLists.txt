# validation: see docs/architecture.md
