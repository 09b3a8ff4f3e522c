"""Model files: YAML with a format tag, a version and a checksum of the body, so a truncated or
edited file is refused with a clear error instead of giving silently wrong posteriors."""
import hashlib
import json
from pathlib import Path

import yaml

from .continuous import ContinuousModel
from .models import MODEL_KINDS as _BASE_KINDS

MODEL_KINDS = dict(_BASE_KINDS, **{ContinuousModel.kind: ContinuousModel})

FORMAT = "bi-intent-model"
VERSION = 1


class ModelFileError(ValueError):
    """A model file that cannot be used; names the file and what is wrong."""


def _checksum(body):
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def default_model_path():
    """The model shipped with the package: src/bi_intent_ros/models/default.yaml."""
    return Path(__file__).resolve().parents[2] / "models" / "default.yaml"


def model_to_text(model):
    body = model.to_dict()
    doc = {"format": FORMAT, "version": VERSION, "checksum": _checksum(body), "model": body}
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)


def save_model(model, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(model_to_text(model))
    return path


def load_model(path=None):
    """Load a model saved by save_model (the shipped default when path is None)."""
    path = Path(path) if path is not None else default_model_path()
    try:
        text = path.read_text()
    except OSError as e:
        raise ModelFileError(f"{path}: cannot read model file ({e.strerror})") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ModelFileError(f"{path}: not valid YAML, the file is truncated or corrupted ({e})") from None
    if not isinstance(doc, dict):
        raise ModelFileError(f"{path}: not a model file (expected a mapping with 'format: {FORMAT}')")
    if doc.get("format") != FORMAT:
        raise ModelFileError(f"{path}: field 'format' is {doc.get('format')!r}, expected {FORMAT!r}")
    if doc.get("version") != VERSION:
        raise ModelFileError(f"{path}: field 'version' is {doc.get('version')!r}, this library reads version {VERSION}")
    body = doc.get("model")
    if not isinstance(body, dict):
        raise ModelFileError(f"{path}: field 'model' is missing, the file is truncated")
    if doc.get("checksum") != _checksum(body):
        raise ModelFileError(f"{path}: checksum mismatch, the file is truncated or was edited")
    kind = body.get("kind")
    if kind not in MODEL_KINDS:
        raise ModelFileError(f"{path}: field 'model.kind' is {kind!r}, expected one of {', '.join(MODEL_KINDS)}")
    try:
        return MODEL_KINDS[kind].from_dict(body)
    except KeyError as e:
        raise ModelFileError(f"{path}: field 'model.{e.args[0]}' is missing") from None
    except (TypeError, ValueError) as e:
        raise ModelFileError(f"{path}: bad model content: {e}") from None
