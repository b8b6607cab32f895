# planners: see docs/architecture.md
