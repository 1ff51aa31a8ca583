"""foldenv: multi-step planning for a PR2 folding a chair."""
