"""`bi-intent` command line: generate, train, evaluate (DESIGN.md contract).

Subcommands are registered in COMMANDS as name -> (add_arguments, run); a module adds one with
`register(name, help, add_arguments, run)`. bi_intent.bag_score, when present, is imported and
may call register() itself.
"""
import argparse
import importlib
import sys
import time

from bi_cli import existing_output, write_json

COMMANDS = {}


def register(name, help, add_arguments, run):
    """add_arguments(parser) fills the subparser; run(args) -> exit code."""
    COMMANDS[name] = (help, add_arguments, run)


class Progress:
    """Progress lines on stderr with the elapsed time."""

    def __init__(self, quiet=False):
        self.t0 = time.monotonic()
        self.quiet = quiet

    def __call__(self, msg):
        if not self.quiet:
            print(f"[{time.monotonic() - self.t0:6.1f}s] {msg}", file=sys.stderr, flush=True)


def _refuse_existing(path, force, what):
    msg = existing_output(path, force, what, "bi-intent")
    if msg:
        raise SystemExit(msg)


# ----------------------------------------------------------------------------- generate

def _gen_args(p):
    p.add_argument("out", help="output dataset directory")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--per-object", type=int, default=None, help="trajectories per object (default 10)")
    p.add_argument("--switches", action="store_true", help="every trajectory changes intent once (p_switch=1)")
    p.add_argument("--set", action="append", default=[], metavar="KNOB=VALUE",
                   help="override a generator knob (see docs/LIBRARY.md); repeatable")
    p.add_argument("--test-set", action="append", default=[], metavar="KNOB=VALUE",
                   help="a test person unlike the train person: the test split's trajectories get "
                        "this knob on top of --set (person and noise knobs only); repeatable; "
                        "splits.yaml then names the people")
    p.add_argument("--force", action="store_true", help="write into a non-empty directory")


def _gen_run(a):
    from .generator import GeneratorConfig, generate_dataset
    _refuse_existing(a.out, a.force, "output directory")
    cfg = GeneratorConfig()
    if a.per_object is not None:
        a.set.append(f"per_object={a.per_object}")
    try:
        cfg = cfg.with_overrides(a.set)
        test_cfg = cfg.with_overrides(a.test_set, flag="--test-set") if a.test_set else None
        root = generate_dataset(a.out, seed=a.seed, cfg=cfg, switches=a.switches, test_cfg=test_cfg)
    except ValueError as e:
        raise SystemExit(f"bi-intent generate: {e}")
    n = cfg.n_objects
    who = f"; test person: {', '.join(a.test_set)}" if a.test_set else ""
    print(f"wrote {root} ({n} objects, {cfg.per_object} trajectories per object, seed {a.seed}{who})")
    return 0


# ----------------------------------------------------------------------------- train

def _thresholds(ds, a, say):
    if not a.learn_thresholds:
        return None
    if not a.fixed_features:
        raise SystemExit("bi-intent: --learn-thresholds goes with --fixed-features (the fitted front "
                         "end learns the palm thresholds itself)")
    from .pipeline import learn_hand_thresholds
    import math
    fp = learn_hand_thresholds(ds)
    say(f"learned gamma_h {math.degrees(fp['gamma_h']):.0f} deg, gamma_v {math.degrees(fp['gamma_v']):.0f} deg")
    return fp


def _train_args(p):
    p.add_argument("data", help="mrl-1 dataset directory")
    p.add_argument("--out", required=True, help="model file to write (YAML)")
    p.add_argument("--modalities", default=None, help="comma list of head,hand,velocity (default all)")
    p.add_argument("--method", default="bayesian_intention",
                   help="bayesian_intention (default), head_baseline, hand_orientation_baseline, "
                        "hand_velocity_baseline or switching_intention")
    p.add_argument("--learn-thresholds", action="store_true",
                   help="with --fixed-features: learn only gamma_h, gamma_v from the train split")
    p.add_argument("--fixed-features", action="store_true",
                   help="keep the documented feature constants (velocity window 0.133 s, min_speed "
                        "0.25 m/s, palm thresholds 50/130 deg) instead of fitting them on the train split")
    p.add_argument("--force", action="store_true", help="overwrite an existing model file")


def _load_warned(path, command):
    """load_dataset, and its coverage warnings on stderr (one line each, naming the dataset)."""
    from .dataset import coverage_warnings, load_dataset
    ds = load_dataset(path)
    for w in coverage_warnings(ds):
        print(f"bi-intent {command}: warning: {w}", file=sys.stderr)
    return ds


def _train_run(a):
    from .model_io import save_model
    from .models import parse_modalities
    from .pipeline import train
    _refuse_existing(a.out, a.force, "model file")
    say = Progress()
    ds = _load_warned(a.data, "train")
    say(f"loaded {len(ds.trajectories)} trajectories, training {a.method} on {len(ds.splits['train'])}")
    fp = _thresholds(ds, a, say)
    try:
        mods = parse_modalities(a.modalities)
        model = train(ds, a.method, mods, feature_params=fp, progress=say, fixed_features=a.fixed_features)
    except ValueError as e:
        raise SystemExit(f"bi-intent train: {e}")
    save_model(model, a.out)
    print(f"feature parameters ({'fixed' if a.fixed_features or fp else 'fitted on the train split'}): "
          f"{format_feature_params(model.feature_params)}")
    print(f"wrote {a.out} ({model.name}, modalities {','.join(model.modalities)})")
    return 0


def format_feature_params(p):
    import math
    return (f"velocity_window_s {p['velocity_window_s']:.4f}, min_speed {p['min_speed']:.3f} m/s, "
            f"gamma_h {math.degrees(p['gamma_h']):.1f} deg, gamma_v {math.degrees(p['gamma_v']):.1f} deg, "
            f"long_window_s {p['long_window_s']:.3f}")


# ----------------------------------------------------------------------------- evaluate

def _eval_args(p):
    p.add_argument("data", help="mrl-1 dataset directory")
    p.add_argument("--json", required=True, help="results file to write")
    p.add_argument("--modalities", default=None, help="comma list of head,hand,velocity (default all)")
    p.add_argument("--plots", default=None, metavar="DIR", help="write confusion and posterior PNGs here")
    p.add_argument("--train-on", default=None, metavar="DATA2",
                   help="learn on this dataset's train split instead (generalisation to another scene)")
    p.add_argument("--learn-thresholds", action="store_true",
                   help="with --fixed-features: learn only gamma_h, gamma_v from the train split")
    p.add_argument("--fixed-features", action="store_true",
                   help="every method keeps the documented feature constants instead of fitting them")
    p.add_argument("--methods", default=None, help="comma list of methods to run (default all)")
    p.add_argument("--no-adapt", action="store_true",
                   help="a fresh filter per test trajectory (no person adaptation carried over)")
    p.add_argument("--force", action="store_true", help="overwrite an existing results file / plots")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def _eval_run(a):
    from .models import parse_modalities
    from .pipeline import STREAM_RETURN_S, evaluate
    _refuse_existing(a.json, a.force, "results file")
    if a.plots:
        _refuse_existing(a.plots, a.force, "plots directory")
    say = Progress(a.quiet)
    ds = _load_warned(a.data, "evaluate")
    say(f"loaded {a.data}: {len(ds.trajectories)} trajectories")
    train_ds = _load_warned(a.train_on, "evaluate") if a.train_on else None
    fp = _thresholds(train_ds or ds, a, say)
    try:
        methods = [m.strip() for m in a.methods.split(",") if m.strip()] if a.methods else None
        result, runs = evaluate(ds, parse_modalities(a.modalities), progress=say, train_ds=train_ds,
                                feature_params=fp, fixed_features=a.fixed_features, methods=methods,
                                adapt=not a.no_adapt)
    except ValueError as e:
        raise SystemExit(f"bi-intent evaluate: {e}")
    if a.plots:
        from .plots import write_plots
        for f in write_plots(ds, result, runs, a.plots):
            say(f"wrote {f}")
    write_json(a.json, result)
    print(format_table(result))
    for name, m in result["methods"].items():
        print(f"{name} feature parameters: {format_feature_params(m['feature_params'])}")
    print("as a live stream (the test takes back to back through one filter, a "
          f"{STREAM_RETURN_S:g} s return between them; not Table I): " +
          ", ".join(f"{name} {m['stream_accuracy']:.2f} %" for name, m in result["methods"].items()))
    for name, why in result.get("skipped", {}).items():
        print(f"skipped {name}: {why}")
    print(f"wrote {a.json}")
    return 0


def format_table(result):
    rows = ["| method | accuracy % | precision % | F1 % | latency us (median) | early fraction (median) |",
            "| --- | --- | --- | --- | --- | --- |"]
    for name, m in result["methods"].items():
        rows.append(f"| {name} | {m['accuracy']:.2f} | {m['precision']:.2f} | {m['f1']:.2f} | "
                    f"{m['latency_us_median']:.1f} | {m['early_fraction_median']:.3f} |")
    return "\n".join(rows)


register("generate", "write a synthetic mrl-1 dataset", _gen_args, _gen_run)
register("train", "learn a model from a dataset's train split", _train_args, _train_run)
register("evaluate", "train every method and score it on the test split (Table I)", _eval_args, _eval_run)

if __name__ == "__main__":             # run as `python -m bi_intent.cli`: plug-ins importing
    sys.modules.setdefault("bi_intent.cli", sys.modules[__name__])  # bi_intent.cli register here
from .robustness import register_command as _register_robustness  # noqa: E402
_register_robustness()
for _plugin in ("bi_intent.bag_score", "bi_intent.export_bag"):  # score-bag, export-bag: if
    try:                                                         # present, they register
        importlib.import_module(_plugin)                         # themselves
    except ImportError as e:
        if getattr(e, "name", None) != _plugin:
            raise


def main(argv=None):
    from .dataset import DatasetError
    from .model_io import ModelFileError
    parser = argparse.ArgumentParser(prog="bi-intent", description="Bayesian Intention tools")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, (help, add, _) in COMMANDS.items():
        add(sub.add_parser(name, help=help))
    args = parser.parse_args(argv)
    try:
        return COMMANDS[args.command][2](args)
    except (DatasetError, ModelFileError) as e:
        print(f"bi-intent {args.command}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    # run the registry of the importable module (bi_intent.cli), which is the one other modules
    # such as bag_score register into, not this __main__ copy's
    from bi_intent.cli import main as _main
    sys.exit(_main())
