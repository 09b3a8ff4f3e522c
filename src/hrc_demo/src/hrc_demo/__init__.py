"""The demo: robot executive, episode recorder and report, and the hrc-bench policy comparison."""
