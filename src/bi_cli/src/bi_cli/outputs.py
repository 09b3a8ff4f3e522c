"""Nothing saved is overwritten by accident: every command that writes a results file, a model,
a dataset or a snapshot refuses an existing one unless the user passed --force."""
from pathlib import Path


def existing_output(path, force, what, prog, flag="--force"):
    """The one-line refusal when `path` is an existing file or a non-empty directory and `force`
    is false, else None (a missing path, an empty directory, None). `what` names the output
    ("results file"), `prog` the command, `flag` what overrides the refusal. The caller ends
    with it in its own way (argparse's exit status 2, or SystemExit(message))."""
    if path is None or force:
        return None
    p = Path(path)
    if p.is_file() or (p.is_dir() and any(p.iterdir())):
        return f"{prog}: {what} {p} already exists; pass {flag} to overwrite it"
    return None


def write_json(path, obj, default=None):
    """Write `obj` as indented JSON to `path`, creating its folder, through a temporary file
    renamed into place (a run that ends mid-write leaves no half file; a missing folder never
    loses a finished benchmark's results). `default`: json.dumps's fallback for other types."""
    import json
    import os
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2, default=default) + "\n")
    os.replace(tmp, p)
