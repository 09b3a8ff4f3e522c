"""Command-line conventions shared by the workspace's tools."""
from .outputs import existing_output  # noqa: F401
