from bi_cli import existing_output


def test_an_existing_file_or_full_folder_is_refused_by_name(tmp_path):
    f = tmp_path / "r.json"
    f.write_text("{}")
    assert existing_output(f, False, "results file", "tool") == \
        f"tool: results file {f} already exists; pass --force to overwrite it"
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "x").write_text("1")
    assert "output directory" in existing_output(tmp_path / "d", False, "output directory", "tool")
    assert existing_output(str(f), False, "bag", "recorder", flag="force:=true").endswith(
        "pass force:=true to overwrite it")
    assert f.read_text() == "{}"                         # nothing touched


def test_force_a_missing_path_or_an_empty_folder_pass(tmp_path):
    f = tmp_path / "r.json"
    f.write_text("{}")
    assert existing_output(f, True, "results file", "tool") is None
    assert existing_output(tmp_path / "new.json", False, "results file", "tool") is None
    (tmp_path / "empty").mkdir()
    assert existing_output(tmp_path / "empty", False, "output directory", "tool") is None
    assert existing_output(None, False, "results file", "tool") is None


def test_results_land_in_a_folder_that_did_not_exist(tmp_path):
    import json
    from bi_cli import write_json
    out = tmp_path / "new" / "deeper" / "r.json"
    write_json(out, {"x": 1.5, "n": float("nan")}, default=float)
    assert json.loads(out.read_text().replace("NaN", "null"))["x"] == 1.5
    assert list(out.parent.iterdir()) == [out]          # no temporary file left behind
