"""Command-line conventions shared by the workspace's tools."""
from .outputs import existing_output, write_json  # noqa: F401
