"""Training learned search heuristics with Stable-Baselines3."""
