"""The Python package against the CLI: same files, same errors; arrays, options, single stages.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH = the build tree's python/ folder and
SSS_SLAM_CLI = the sss-slam binary.
"""

import json
import os
import subprocess

import numpy as np
import pytest

import sss_slam

CLI = os.environ.get("SSS_SLAM_CLI", "sss-slam")


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    folder = tmp_path_factory.mktemp("survey") / "small"
    survey = sss_slam.simulate("small", seed=1, out=folder)
    return folder, survey


@pytest.fixture(scope="module")
def runs(small, tmp_path_factory):
    """The same run through the CLI and through Python."""
    folder, _ = small
    base = tmp_path_factory.mktemp("runs")
    subprocess.run([CLI, "run", str(folder), "--out", str(base / "cli")], check=True, capture_output=True)
    stages = []
    result = sss_slam.run(folder, out=base / "py", progress=lambda stage, f: stages.append((stage, f)))
    return base / "cli", base / "py", result, stages


def without_timings(run_json):
    j = json.loads(run_json)
    for key in ("seconds", "peak_rss_mib", "input", "input_absolute"):
        j.pop(key)
    for s in j["stages"]:
        s.pop("seconds")
        s.pop("cpu_s")
        s.pop("peak_rss_mib")
        s.pop("parts_s", None)
    return j


def test_python_run_writes_the_cli_files_byte_for_byte(runs):
    cli, py, result, _ = runs
    names = sorted(os.listdir(cli))
    assert names == sorted(os.listdir(py))
    assert "trajectory_slam.csv" in names and "mosaic_slam.tif" in names
    for name in names:
        a, b = (cli / name).read_bytes(), (py / name).read_bytes()
        if name == "run.json":
            assert without_timings(a) == without_timings(b)
        else:
            assert a == b, name
    assert sorted(result.files_written) == names
    assert result.out == str(py)


def test_run_result_arrays_match_the_files(runs, small):
    _, py, result, _ = runs
    _, survey = small
    slam = result.trajectory_slam
    assert slam.shape == (survey.num_pings,)
    assert slam.dtype.names[:5] == ("swath", "ping", "time_s", "north_m", "east_m")
    rows = np.genfromtxt(py / "trajectory_slam.csv", delimiter=",", names=True)
    assert np.allclose(rows["x"], slam["north_m"], atol=1e-9)
    assert np.allclose(rows["y"], slam["east_m"], atol=1e-9)
    # The correction is real: SLAM is not the DR, and the ATE matches run.json.
    assert np.max(np.hypot(slam["north_m"] - result.trajectory_dr["north_m"],
                           slam["east_m"] - result.trajectory_dr["east_m"])) > 0.05
    run_json = json.loads((py / "run.json").read_text())
    assert result.ate_m["slam"] == pytest.approx(run_json["ate_m"]["slam"], rel=1e-12)
    closures = result.loop_closures
    assert len(closures) == run_json["counts"]["relative_pose_problems"]
    assert np.sum(closures["outcome"] == b"accepted") == run_json["counts"]["loop_closures"]
    assert len(result.matches) == run_json["counts"]["matches"]


def test_progress_reports_every_stage_in_order(runs):
    *_, stages = runs
    names = [s for s, _ in stages]
    # With an output folder and two or more threads the files are written last, together.
    last = "writing" if (os.cpu_count() or 1) > 1 else "mosaics"
    assert names[0] == "reading" and "pose graph" in names and "mosaics" in names and names[-1] == last
    fractions = [f for _, f in stages]
    assert fractions == sorted(fractions)


def test_waterfalls_are_read_only_views_kept_alive_by_the_survey(small):
    folder, _ = small
    survey = sss_slam.read_survey(folder)
    w = survey.waterfall(0)
    assert w.dtype == np.float32 and w.shape == (survey.navigation[survey.navigation["swath"] == 0].size,
                                                   2 * survey.bins_per_side)
    assert not w.flags.writeable and not w.flags.owndata
    again = survey.waterfall(0)
    assert np.shares_memory(w, again)  # no copy: both view the C++ image
    del survey
    assert np.isfinite(w).all() and w.max() > 0  # still valid: the view keeps the survey alive


def test_in_memory_run_keeps_the_mosaics(small):
    folder, _ = small
    r = sss_slam.run(folder, loop_closures=False)
    assert r.out is None and r.files_written == []
    m = r.mosaic("slam")
    grid = r.mosaic_grid("slam")
    assert m.shape == (grid["rows"], grid["cols"]) and np.isfinite(m).any()
    # Without closures nor fixes the SLAM trajectory is the DR.
    assert np.array_equal(r.trajectory_slam, r.trajectory_dr)
    assert r.canonical_image(0).ndim == 2


def test_keyword_options_use_the_config_names(small, tmp_path):
    folder, _ = small
    defaults = sss_slam.config_defaults()
    assert defaults["relative_pose"]["sigma_range_m"] == 0.1
    assert defaults["relative_pose"]["acceptance"] == "consistency"
    r = sss_slam.run(folder, mosaics=False, acceptance="disagreement_reduction",
                     pose_graph={"closure_loss_scale": 3.0})
    config = r.run_json["config"]
    assert config["acceptance"] == "disagreement_reduction"
    assert config["closure_loss_scale"] == 3.0


def test_errors_are_input_errors_with_the_cli_messages(small, tmp_path):
    folder, _ = small
    with pytest.raises(sss_slam.InputError, match="no such survey"):
        sss_slam.run(tmp_path / "missing")
    with pytest.raises(sss_slam.InputError, match="unknown keyword argument 'sigma_rnage_m'"):
        sss_slam.run(folder, sigma_rnage_m=0.1)
    # The same validation and message as the config file's.
    config = tmp_path / "bad.yaml"
    config.write_text("relative_pose:\n  sigma_range_m: -1\n")
    cli = subprocess.run([CLI, "run", str(folder), "--config", str(config), "--out", str(tmp_path / "o")],
                         capture_output=True, text=True)
    assert cli.returncode == 2
    cli_reason = cli.stderr.strip().split(": ")[-1]
    with pytest.raises(sss_slam.InputError) as error:
        sss_slam.run(folder, sigma_range_m=-1)
    assert str(error.value).endswith(cli_reason)
    with pytest.raises(sss_slam.InputError, match="expected a number"):
        sss_slam.run(folder, sigma_range_m="far")
    bad = tmp_path / "bad.xtf"
    bad.write_bytes(b"\x7b\x01" + b"\x00" * 100)
    with pytest.raises(sss_slam.InputError, match="bad.xtf"):
        sss_slam.read_survey(bad)
    with pytest.raises(sss_slam.InputError, match="unknown preset"):
        sss_slam.simulate("nope")


def test_a_failing_progress_callback_stops_the_run_and_leaves_no_folder(small, tmp_path):
    folder, _ = small

    def stop(stage, fraction):
        if stage == "pose graph":
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        sss_slam.run(folder, out=tmp_path / "run", progress=stop)
    assert os.listdir(tmp_path) == []  # neither the folder nor its temporary sibling


def test_the_stages_one_by_one_give_the_runs_results(small, runs):
    folder, _ = small
    *_, result, _ = runs
    survey = sss_slam.read_survey(folder)
    m = sss_slam.match(survey)
    assert len(m.overlapping_pairs) >= 2
    assert np.array_equal(m.matches, result.matches)
    closures = sss_slam.relative_poses(survey, m)
    assert closures.problems == len(result.loop_closures) and closures.accepted > 0
    slam = sss_slam.pose_graph(survey, closures)
    assert np.array_equal(slam, result.trajectory_slam)
    # The graph's rejections are marked on the closures, as in the run.
    assert np.array_equal(closures.loop_closures, result.loop_closures)


def test_evaluate_returns_the_metrics_it_writes(runs):
    _, py, result, _ = runs
    metrics = sss_slam.evaluate(py, report=False)
    assert metrics["ate"]["slam"]["rmse_m"] == pytest.approx(result.ate_m["slam"], abs=1e-4)
    assert json.loads((py / "metrics.json").read_text())["ate"] == metrics["ate"]
    assert "observable_ate" in metrics


def test_simulate_writes_the_cli_survey_folder(small, tmp_path):
    folder, _ = small
    subprocess.run([CLI, "simulate", "--preset", "small", "--seed", "1", "--no-previews", "--out",
                    str(tmp_path / "cli")], check=True, capture_output=True)
    for root, _, files in os.walk(tmp_path / "cli"):
        for name in files:
            rel = os.path.relpath(os.path.join(root, name), tmp_path / "cli")
            assert (tmp_path / "cli" / rel).read_bytes() == (folder / rel).read_bytes(), rel


def test_the_documented_example_runs_on_an_xtf_file(small, tmp_path):
    folder, _ = small
    xtf = tmp_path / "small.xtf"
    subprocess.run([CLI, "write-xtf", str(folder), "--out", str(xtf)], check=True, capture_output=True)
    example = os.path.join(os.path.dirname(__file__), "..", "..", "python", "examples", "xtf_to_mosaic.py")
    done = subprocess.run([os.sys.executable, example, str(xtf), str(tmp_path / "out")], capture_output=True,
                          text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    assert "loop closures" in done.stdout
    png = (tmp_path / "out" / "trajectory_and_mosaic.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000
    assert (tmp_path / "out" / "run" / "run.gpkg").exists()


def test_geojson_positions_are_longitude_latitude_of_the_csv_pings(runs, small):
    _, py, result, _ = runs
    lat0, lon0, _ = small[1].origin
    features = json.loads((py / "trajectories.geojson").read_text())["features"]
    points = [f for f in features if f["geometry"]["type"] == "Point" and f["properties"]["trajectory"] == "slam"]
    slam = result.trajectory_slam
    assert len(points) == len(slam)
    # Near the origin a transverse Mercator is a plain scaling: metres per degree of latitude and
    # of longitude (WGS 84, at lat0); good to ~1e-7 deg within a few hundred metres.
    m_per_deg_lat = 111132.954 - 559.822 * np.cos(2 * np.radians(lat0))
    m_per_deg_lon = 111412.84 * np.cos(np.radians(lat0))
    for k in (0, len(points) // 2, len(points) - 1):
        lon, lat = points[k]["geometry"]["coordinates"]
        p = points[k]["properties"]
        row = slam[(slam["swath"] == p["swath"]) & (slam["ping"] == p["ping"])][0]
        assert lat == pytest.approx(lat0 + row["north_m"] / m_per_deg_lat, abs=2e-6)
        assert lon == pytest.approx(lon0 + row["east_m"] / m_per_deg_lon, abs=2e-6)
        assert p["heading_deg"] == pytest.approx(np.degrees(row["yaw_rad"]) % 360.0, abs=1e-6)
