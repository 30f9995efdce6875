"""The thesis's chapters as reproducible jobs: chapters 4, 5, 6, relational tasks, the worked example, separability."""
