"""hrc-bench's command line: it refuses to overwrite a results file without --force (before
any work), like the other commands."""
import pytest

from hrc_demo import bench


def test_hrc_bench_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = tmp_path / "keep.json"
    out.write_text("keep me")
    with pytest.raises(SystemExit) as e:
        bench.main(["--episodes", "1", "--json", str(out)])
    assert e.value.code == 2 and out.read_text() == "keep me"
    err = capsys.readouterr().err
    assert str(out) in err and "--force" in err and len(err.strip().splitlines()) == 1
