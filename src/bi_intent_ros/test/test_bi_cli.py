"""bi-intent generate / train / evaluate end to end (in process), overwrite protection, the
shipped model, and the claims of LIBRARY.md about our model versus the paper's."""
import json
from pathlib import Path

import pytest

from bi_intent import cli
from bi_intent.dataset import load_dataset
from bi_intent.generator import GeneratorConfig, generate
from bi_intent.dataset import Dataset
from bi_intent.model_io import default_model_path, load_model, model_to_text
from bi_intent.pipeline import evaluate, train

PKG = Path(__file__).resolve().parents[1]
DEFAULT_DATA = PKG / "data" / "mrl1_default"
PAPER = ("bayesian_intention", "head_baseline", "hand_orientation_baseline", "hand_velocity_baseline")


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    root = tmp_path_factory.mktemp("cli") / "d"
    assert cli.main(["generate", str(root), "--seed", "2", "--per-object", "3"]) == 0
    return root


def test_generate_train_evaluate(data, tmp_path, capsys):
    model = tmp_path / "m.yaml"
    assert cli.main(["train", str(data), "--out", str(model)]) == 0
    assert load_model(model).name == "bayesian_intention"
    assert cli.main(["train", str(data), "--out", str(tmp_path / "s.yaml"), "--method", "switching_intention"]) == 0
    assert load_model(tmp_path / "s.yaml").name == "switching_intention"
    out = tmp_path / "r.json"
    plots = tmp_path / "plots"
    assert cli.main(["evaluate", str(data), "--json", str(out), "--plots", str(plots)]) == 0
    res = json.loads(out.read_text())
    assert set(PAPER) <= set(res["methods"]) and "switching_intention" in res["methods"]
    for m in res["methods"].values():
        for key in ("accuracy", "precision", "f1", "latency_us_median", "early_fraction_median"):
            assert key in m
        assert 0 <= m["accuracy"] <= 100 and 0 <= m["early_fraction_median"] <= 1 and m["latency_us_median"] > 0
    assert res["labels"] == ["milk", "banana", "cereal"]
    assert set(res["confusion"]) == set(res["methods"])
    pngs = sorted(plots.glob("*.png"))
    assert {f"confusion_{m}.png" for m in res["methods"]} <= {p.name for p in pngs}
    assert any(p.name.startswith("posterior_") for p in pngs)
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    err = capsys.readouterr().err
    assert "training bayesian_intention" in err and "scored" in err     # progress lines


def test_evaluate_never_overwrites_without_force(data, tmp_path):
    out = tmp_path / "r.json"
    out.write_text("keep me")
    with pytest.raises(SystemExit) as e:
        cli.main(["evaluate", str(data), "--json", str(out), "--quiet"])
    assert str(out) in str(e.value) and "--force" in str(e.value)
    assert out.read_text() == "keep me"
    assert cli.main(["evaluate", str(data), "--json", str(out), "--quiet", "--force"]) == 0
    assert "methods" in json.loads(out.read_text())


def test_generate_refuses_a_non_empty_directory(data):
    with pytest.raises(SystemExit, match="already exists"):
        cli.main(["generate", str(data)])


def test_modalities_restrict_the_methods(data, tmp_path):
    out = tmp_path / "h.json"
    assert cli.main(["evaluate", str(data), "--json", str(out), "--modalities", "head", "--quiet"]) == 0
    res = json.loads(out.read_text())
    assert set(res["methods"]) == {"bayesian_intention", "head_baseline", "switching_intention",
                                   "continuous_intention"}
    assert res["methods"]["bayesian_intention"]["modalities"] == ["head"]
    with pytest.raises(SystemExit, match="--modalities: unknown"):
        cli.main(["evaluate", str(data), "--json", str(tmp_path / "x.json"), "--modalities", "nose"])


def test_bad_dataset_is_a_clear_error(tmp_path, capsys):
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "scene.yaml").write_text("format: mrl-0\n")
    assert cli.main(["evaluate", str(tmp_path / "d"), "--json", str(tmp_path / "o.json")]) == 2
    assert "format" in capsys.readouterr().err


def test_shipped_models_are_what_train_makes():
    """The commands of LIBRARY.md remake the shipped files byte for byte: the paper's network
    with its fitted front end, switching_intention with the fixed constants (the demo's model),
    continuous_intention fitted."""
    ds = load_dataset(DEFAULT_DATA)
    assert default_model_path().is_file()
    assert model_to_text(train(ds, "bayesian_intention")) == default_model_path().read_text()
    switching = PKG / "models" / "switching_intention.yaml"
    assert model_to_text(train(ds, "switching_intention", fixed_features=True)) == switching.read_text()
    ours = PKG / "models" / "continuous_intention.yaml"
    assert model_to_text(train(ds, "continuous_intention")) == ours.read_text()


def test_our_model_beats_the_paper_on_default_split_and_with_switches():
    res, _ = evaluate(load_dataset(DEFAULT_DATA), methods=["bayesian_intention", "switching_intention"])
    m = res["methods"]
    assert m["switching_intention"]["accuracy"] > m["bayesian_intention"]["accuracy"]
    assert m["switching_intention"]["f1"] > m["bayesian_intention"]["f1"]
    scene, trajs, splits = generate(11, GeneratorConfig(), switches=True)[:3]
    res, _ = evaluate(Dataset(Path("."), scene, {t.id: t for t in trajs}, splits),
                      methods=["bayesian_intention", "switching_intention"])
    m = res["methods"]
    assert m["switching_intention"]["accuracy"] > m["bayesian_intention"]["accuracy"]
    assert m["switching_intention"]["f1"] > m["bayesian_intention"]["f1"]


@pytest.mark.parametrize("args, expect", [
    (["--per-object", "0"], "per_object must be >= 1"),
    (["--set", "p_glance=2"], "p_glance must be in [0, 1]"),
    (["--set", "nope=1"], "unknown knob 'nope'"),
    (["--set", "reach_s=fast"], "malformed value 'fast'"),
])
def test_generate_rejects_bad_knobs(tmp_path, args, expect):
    with pytest.raises(SystemExit) as e:
        cli.main(["generate", str(tmp_path / "g")] + args)
    assert expect in str(e.value)


def test_learned_thresholds_go_into_the_model(data, tmp_path):
    import math
    from bi_intent.pipeline import learn_hand_thresholds
    fp = learn_hand_thresholds(load_dataset(data))
    assert math.radians(20) <= fp["gamma_h"] < fp["gamma_v"] <= math.radians(165)
    out = tmp_path / "m.yaml"
    assert cli.main(["train", str(data), "--out", str(out), "--learn-thresholds", "--fixed-features"]) == 0
    m = load_model(out)
    assert m.feature_params["gamma_h"] == pytest.approx(fp["gamma_h"])
    assert m.feature_params["gamma_v"] == pytest.approx(fp["gamma_v"])


def test_a_dataset_without_wrist_columns_warns_naming_the_keypoint_and_modalities(data, tmp_path, capsys):
    from bi_intent.dataset import KEYPOINT_NAMES, coverage_warnings, write_dataset
    ds = load_dataset(data)
    assert coverage_warnings(ds) == []
    no_wrist = write_dataset(tmp_path / "nw", ds.scene, ds.trajectories, splits=ds.splits,
                             keypoints=[n for n in KEYPOINT_NAMES if n != "wrist"])
    assert cli.main(["train", str(no_wrist), "--out", str(tmp_path / "m.yaml")]) == 0
    err = capsys.readouterr().err
    line = next(x for x in err.splitlines() if "warning" in x)
    assert "wrist" in line and "hand velocity" in line and str(no_wrist) in line
    assert "index_mcp" not in line.split("never observed")[0]     # only the missing keypoint


@pytest.mark.parametrize("argv, words", [
    (["train", "{data}", "--out", "{tmp}/m.yaml", "--modalities", "head,tail"], ["--modalities", "tail"]),
    (["train", "{data}", "--out", "{tmp}/m.yaml", "--method", "bogus"], ["bogus", "bayesian_intention"]),
    (["evaluate", "{data}", "--json", "{tmp}/r.json", "--modalities", "head,tail", "--quiet"], ["tail"]),
    (["generate", "{tmp}/g", "--set", "fps=nan"], ["fps", "nan"]),
])
def test_bad_arguments_are_one_line_errors(data, tmp_path, argv, words):
    argv = [a.replace("{data}", str(data)).replace("{tmp}", str(tmp_path)) for a in argv]
    with pytest.raises(SystemExit) as e:
        cli.main(argv)
    msg = str(e.value)
    assert len(msg.splitlines()) == 1 and all(w in msg for w in words), msg
