"""Trials, campaigns, sweeps and replays from Python, against the command line's own results."""

import json
import math
import re
import os
import shutil
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

import catchsim

GOLDEN = Path(__file__).resolve().parents[2] / "replays" / "golden"
# Measured compute times differ run to run; everything else must be the same bits.
MEASURED = {"mean_plan_ms", "max_plan_ms", "slow_plans", "plan_ms"}


def cli(*args):
    return subprocess.run([os.environ["CATCHSIM_BIN"], *map(str, args)], check=True, capture_output=True, text=True)


def decided(result):
    return {k: v for k, v in result.items() if k not in MEASURED}


# The same trial three ways: flags as the CLI takes them, and the keywords Python takes.
TRIALS = [
    (["--planner", "ds"], dict(planner="ds")),
    (["--planner", "sqp", "--distribution", "fig5", "--index", "3", "--profile", "lab"],
     dict(planner="sqp", distribution="fig5", index=3, profile="lab")),
    (["--planner", "ds+sqp", "--oracle", "--throw", "2.8,2.6,1.5,-2.3,-2.2,4.7", "--latency", "0.05"],
     dict(planner="ds+sqp", oracle=True, throw=[2.8, 2.6, 1.5, -2.3, -2.2, 4.7], latency=0.05)),
]


@pytest.mark.parametrize("flags, keywords", TRIALS)
def test_trial_is_the_cli_trial_bit_for_bit(tmp_path, flags, keywords):
    replay = tmp_path / "trial.mcap"
    line = json.loads(cli("run", *flags, "--json", "--record", replay).stdout)
    trial = catchsim.run_trial(**keywords)
    assert trial.done
    assert decided(trial.result) == {k: v for k, v in decided(line).items() if k in trial.result}
    assert trial.outcome == line["outcome"]
    assert np.array_equal(trial.ball_throw["p"], line["throw"]["p"])
    # The state every 10 ms is the replay's exact state stream, and every plan the replay's plan.
    recorded = catchsim.read_replay(replay)
    mine = trial.series()
    assert np.array_equal(mine["states"][::10], recorded.state["states"])
    plans = recorded.channel("/catchsim/plan")
    assert np.array_equal(mine["plans"]["t"], plans["t"])
    assert list(mine["plans"]["status"]) == list(plans["status"])
    assert np.array_equal(mine["plans"]["q_f"], plans["q_f"], equal_nan=True)
    assert np.array_equal(mine["plans"]["t_f"], plans["t_f"], equal_nan=True)
    assert np.array_equal(mine["plans"]["accepted"], plans["accepted"])
    assert trial.config == recorded.config
    # The replay's configuration is a config= (and a manifest's shape): the same trial again.
    h = recorded.header
    again = catchsim.run_trial(config=recorded.config, planner=h["planner"], seed=h["seed"], index=h["index"],
                               oracle=h["oracle"], throw=[*recorded.ball_throw["p"], *recorded.ball_throw["v"]])
    assert decided(again.result) == decided(trial.result)


def test_config_dict_is_the_cli_config_file(tmp_path):
    scenario = {"trial": {"mocap": {"latency": 0.08, "noise_sigma": 0.004}, "plan_latency": 0.01}}
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(scenario))
    line = json.loads(cli("run", "--config", path, "--index", "5", "--distribution", "fig5", "--json").stdout)
    for config in (scenario, path):
        trial = catchsim.run_trial(config=config, index=5, distribution="fig5")
        assert decided(trial.result) == {k: v for k, v in decided(line).items() if k in trial.result}
        assert trial.config["trial"]["mocap"]["latency"] == 0.08


def _leaves(node, path=""):
    if node.get("type") == "object" and "properties" in node:
        for key, sub in node["properties"].items():
            yield from _leaves(sub, f"{path}.{key}" if path else key)
    else:
        yield path, node


def _at(config, path):
    for key in path.split("."):
        config = config[key]
    return config


def _nested(path, value):
    for key in reversed(path.split(".")):
        value = {key: value}
    return value


def _candidates(schema, now, names):
    """Values other than now that the field's schema allows, nearest first; text may also be one of
    names (the pair table's materials, the URDF's links)."""
    kind = schema.get("type")
    if kind == "boolean":
        return [not now]
    if kind == "string":
        return [e for e in schema.get("enum", [*names, now + "_probe"]) if e != now]
    if kind == "array":
        return [[now[0] + d, *now[1:]] for d in (0.01, -0.01, 0.1)]
    lo = schema.get("minimum", schema.get("exclusiveMinimum", -1e300))
    hi = schema.get("maximum", schema.get("exclusiveMaximum", 1e300))
    if kind == "integer":
        return [x for x in (now + 1, now - 1, now + 2, 2 * now, now + 10) if lo <= x <= hi and x != now]
    xs = (now * 1.5, now * 0.5, now + 0.01, now - 0.01, now + 1.0, now + 0.001, now - 0.001, 2.0 * now, now + 10.0,
          0.5 * (lo + hi), lo + 1e-3 * (hi - lo), hi)
    return [x for x in xs if x != now and lo <= x <= hi and not ("exclusiveMinimum" in schema and x <= lo)
            and not ("exclusiveMaximum" in schema and x >= hi)]


def test_every_trial_field_is_reached_by_the_set_keyword_the_config_dict_and_its_flag():
    # The fields from the scenario's schema, as `catchsim reference scenario` writes it; the C++ test
    # FieldRoutes checks the scenario file and the sweep's --param against the same values.
    schema = json.loads(catchsim._engine._command("reference", {"page": "scenario"})["out"])
    defaults = catchsim.Trial().config["trial"]
    flags = {path: flag for flag, path in catchsim._catchsim.scenario_flag_fields()}
    pairs = json.loads((Path(catchsim.assets_dir()) / "contact" / "pairs.json").read_text())["pairs"]
    materials = sorted({p["ball"] for p in pairs} | {p["surface"] for p in pairs})
    urdf = ElementTree.parse(Path(catchsim.assets_dir()) / "robot" / "ur10_ridgeback.urdf")
    links = [link.get("name") for link in urdf.getroot().iter("link")]
    # A controller other than PD's needs one registered: the example plug-in's.
    catchsim.load_plugin(os.environ["CATCHSIM_EXAMPLE_PLUGIN"])
    assert len(flags) == 31
    checked, unreachable = [], []
    for path, node in _leaves(schema["properties"]["trial"]):
        if path in ("planner", "seed", "index", "oracle"):
            continue  # per trial: --planner, --seed, --index, --oracle
        if path in ("cameras", "sensing"):
            continue  # set together, never alone: test_a_trial_senses_by_camera_through_the_keywords
        try:
            now = _at(defaults, path)
        except (KeyError, IndexError):
            continue  # a field only some balls or cups have (a bottle's neck), or a list's (cameras)
        for value in _candidates(node, now, materials + links + ["scaled_pd"]):
            try:
                config = catchsim.Trial(set={path: value}).config["trial"]
            except ValueError:
                continue
            break
        else:
            unreachable.append(path)
            continue
        assert _at(config, path) == pytest.approx(value), path
        assert _at(catchsim.Trial(config={"trial": _nested(path, value)}).config["trial"], path) == pytest.approx(value), path
        if path in flags:
            keyword = flags.pop(path)[2:].replace("-", "_")
            assert _at(catchsim.Trial(**{keyword: value}).config["trial"], path) == pytest.approx(value), (keyword, path)
        checked.append(path)
    assert unreachable == []
    assert flags == {}, "named flags whose field the schema does not have"
    assert len(checked) >= 100


def test_stepping_is_running():
    whole = catchsim.run_trial(planner="ds", distribution="fig5", index=7)
    stepped = catchsim.Trial(planner="ds", distribution="fig5", index=7)
    steps, last_t = 0, -1.0
    while stepped.step():
        steps += 1
        s = stepped.state
        assert s["t"] > last_t and s["q"].shape == (8,) and s["ball_p"].shape == (3,)
        last_t = s["t"]
    assert not stepped.step()  # an ended trial stays ended
    assert decided(stepped.result) == decided(whole.result)
    a, b = stepped.series(), whole.series()
    assert np.array_equal(a["states"], b["states"])
    assert a["states"].shape == (steps + 1, 47)
    assert np.array_equal(a["q"], a["states"][:, 7:15]) and np.array_equal(a["t"], a["states"][:, 0])
    est = a["estimates"]
    assert est["p"].shape == (len(est["t"]), 3) and est["fit"].shape == (len(est["t"]), 9)
    assert len(a["observations"]["t_measured"]) > 50


def test_campaign_is_the_cli_campaign_and_resumes(tmp_path):
    options = dict(throws=8, planner=["ds", "sqp"], distribution="fig5", seed=4)
    cli("campaign", "--throws", 8, "--planner", "ds", "--planner", "sqp", "--distribution", "fig5", "--seed", 4,
        "--out", tmp_path / "cli", "--progress", "none")
    key = lambda r: (r["index"], r["planner"])  # noqa: E731
    expected = sorted((decided(r) for r in catchsim.Campaign(tmp_path / "cli").records()), key=key)

    seen = []
    whole = catchsim.campaign(tmp_path / "py", jobs=2, progress=seen.append, **options)
    assert not whole.stopped
    assert sorted((decided(r) for r in whole.records()), key=key) == expected
    assert [s["done"] for s in seen] == list(range(1, 17)) and seen[-1]["total"] == 16
    assert sum(c for c, _ in seen[-1]["tally"].values()) == whole.summary["planners"][0]["caught"] + \
        whole.summary["planners"][1]["caught"]

    # Stopped by the callback after 5 trials, then resumed: the same records as the whole run.
    part = catchsim.campaign(tmp_path / "stopped", jobs=1, progress=lambda s: s["done"] < 5, **options)
    assert part.stopped and len(part.records()) == 5
    done = catchsim.campaign(tmp_path / "stopped", jobs=1, resume=True, **options)
    assert sorted((decided(r) for r in done.records()), key=key) == expected
    assert done.manifest["campaign"]["throws"] == 8


def test_a_refused_write_is_an_oserror_and_bad_input_a_valueerror(tmp_path):
    # sysfs refuses a new directory even to root (EPERM): the machine's refusal, an OSError.
    with pytest.raises(catchsim.IoError, match="cannot create") as refused:
        catchsim.campaign("/sys/catchsim_campaign", throws=1, planner=["ds"])
    assert isinstance(refused.value, OSError) and not isinstance(refused.value, ValueError)
    # A path that cannot be a directory (its parent is a file) is the input's fault: a ValueError.
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    with pytest.raises(catchsim.InputError, match="Not a directory"):
        catchsim.campaign(blocker / "c", throws=1, planner=["ds"])


def test_an_exception_in_the_callback_stops_the_campaign_and_is_raised(tmp_path):
    class Stop(Exception):
        pass

    def progress(s):
        if s["done"] == 3:
            raise Stop("enough")

    with pytest.raises(Stop):
        catchsim.campaign(tmp_path / "c", throws=6, planner="ds", jobs=1, progress=progress)
    assert len(catchsim.Campaign(tmp_path / "c").records()) == 3
    assert len(catchsim.campaign(tmp_path / "c", throws=6, planner="ds", resume=True).records()) == 6


def test_campaign_flies_a_throws_file_and_errors_name_python_keywords(tmp_path):
    # The user's own throws in closed loop: the rows `throws` wrote fly as the same throws drawn.
    csv = tmp_path / "mine.csv"
    np.savetxt(csv, catchsim.throws(count=4, seed=2), delimiter=",", header="px,py,pz,vx,vy,vz", comments="",
               fmt="%.17g")
    listed = catchsim.campaign(tmp_path / "listed", throws_file=csv, seed=2, planner="ds")
    drawn = catchsim.campaign(tmp_path / "drawn", throws=4, seed=2, planner="ds")
    # (Without an aim column the file's flight time is its closest approach to the catch point.)
    def strip(records):
        for r in records:
            del r["mean_plan_ms"], r["max_plan_ms"], r["slow_plans"], r["plan_ms"], r["throw"]["flight_time"]
        return sorted(records, key=lambda r: (r["index"], r["planner"]))

    assert strip(listed.records()) == strip(drawn.records())
    assert json.loads((tmp_path / "listed" / "manifest.json").read_text())["throws_file"]["hash"].startswith("fnv1a64:")
    # The C++ message told with the keywords of this call, not the command line's flags.
    with pytest.raises(catchsim.InputError, match=r"pass resume=True to continue that campaign, or another out=$"):
        catchsim.campaign(tmp_path / "listed", throws_file=csv, planner="ds")
    with pytest.raises(catchsim.InputError, match=r"^throws: 5, but throws_file .*mine.csv lists 4 throws$"):
        catchsim.campaign(tmp_path / "five", throws_file=csv, throws=5, planner="ds")
    with pytest.raises(catchsim.InputError, match=r"it is a throws CSV: .* take it as throws_file=, "):
        catchsim.campaign(tmp_path / "d", distribution=str(csv))


def test_ctrl_c_stops_a_campaign_that_resume_completes(tmp_path):
    # SIGINT, as Ctrl-C sends it, once the first trial has finished.
    script = f"""
import os, signal, catchsim
def progress(s):
    if s["done"] == 1:
        os.kill(os.getpid(), signal.SIGINT)
try:
    catchsim.campaign({str(tmp_path / "c")!r}, throws=60, planner="ds", jobs=1, progress=progress)
    print("finished")
except KeyboardInterrupt:
    print("interrupted")
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.stdout.strip() == "interrupted", out.stderr
    kept = len(catchsim.Campaign(tmp_path / "c").records())
    assert 1 <= kept < 60
    done = catchsim.campaign(tmp_path / "c", throws=60, planner="ds", resume=True)
    assert len(done.records()) == 60 and not done.stopped


def test_campaign_records_to_dataframe(tmp_path):
    pandas = pytest.importorskip("pandas")
    c = catchsim.campaign(tmp_path / "c", throws=4, planner="ds")
    df = c.to_dataframe()
    assert isinstance(df, pandas.DataFrame) and len(df) == 4
    assert {"index", "planner", "outcome", "cost", "throw_px", "throw_vz", "throw_flight_time"} <= set(df.columns)
    assert list(df["outcome"]) == [r["outcome"] for r in c.records()]


def test_sweep_is_the_cli_sweep(tmp_path):
    cli("sweep", "--param", "mocap.latency=0,0.15", "--throws", 5, "--planner", "ds", "--out", tmp_path / "cli",
        "--progress", "none")
    points = set()
    s = catchsim.sweep(tmp_path / "py", param="mocap.latency=0,0.15", throws=5, planner="ds",
                       progress=lambda p: points.add((p["point"], p["points"])))
    assert points == {(0, 2), (1, 2)}
    assert s.params == ["mocap.latency"]
    mine = [{k: r[k] for k in ("values", "planner", "trials", "caught", "rate", "ci_low", "ci_high", "failures")}
            for r in s.rows()]
    theirs = catchsim.Sweep(tmp_path / "cli").rows()
    assert mine == [{k: r[k] for k in mine[0]} for r in theirs]
    assert len(s.points()) == 2 and len(s.points()[1].records()) == 5
    pandas = pytest.importorskip("pandas")
    df = s.to_dataframe()
    assert list(df["mocap.latency"]) == [0.0, 0.15] and df["mocap.latency"].dtype == float
    assert isinstance(df, pandas.DataFrame)


def test_read_replay_gives_every_channel():
    r = catchsim.read_replay(GOLDEN / "ds_nominal_caught.mcap")
    assert r.complete and r.header["planner"] == "ds" and r.header["format_version"] == 3
    assert r.state["states"].shape[1] == 47 and r.state_fields[0] == "t" and r.state_fields[7] == "q[0]"
    # The named views come from the C++ layout, and name the file's own fields.
    for name, lo, hi, unit in catchsim._catchsim.state_layout():
        assert r.state_fields[lo] == (name if hi == lo + 1 else f"{name}[0]") and unit
        assert np.array_equal(r.state[name], r.state["states"][:, lo] if hi == lo + 1 else r.state["states"][:, lo:hi])
    assert r.state["q"].shape == (len(r.state["t"]), 8) and np.all(np.diff(r.state["t"]) > 0)
    assert r.header["planner"] == "ds" and "mocap" in r.config["trial"] and "planner" not in r.config["trial"]
    assert len(r.ball_throw["p"]) == 3 and r.recorded is None
    assert "<robot" in r.urdf and json.loads(r.robot_json)
    assert set(r.topics) >= {"/catchsim/plan", "/catchsim/joints", "/tf", "/scene", "/robot"}
    plan = r.channel("/catchsim/plan")
    assert plan["q_f"].shape == (len(plan["t"]), 8)
    assert set(plan["status"]) <= {"success", "no_solution", "not_converged"}
    # A plan that found nothing has no q_f in the file: NaN in the arrays.
    failed = plan["status"] != "success"
    assert np.isnan(plan["q_f"][failed]).all() and not np.isnan(plan["q_f"][~failed]).any()
    joints = r.channel("/catchsim/joints")
    assert joints["names"] == catchsim.load_robot().joint_names and joints["q"].shape[1] == 8
    est = r.channel("/catchsim/estimate")
    assert est["p"].shape == (len(est["t"]), 3) and est["fit.a0"].shape == (len(est["t"]), 3)
    assert r.channel("/catchsim/observation")["p"].shape[1] == 3
    assert r.outcome["outcome"] == "caught"
    assert r.messages("/tf")[0][1]["transforms"]
    with pytest.raises(catchsim.InputError, match="Foxglove scene channel"):
        r.channel("/scene")


@pytest.mark.parametrize("name", ["ds_nominal_caught", "recorded_csv_throw4"])
def test_verify_re_simulates_like_catchsim_replay(name):
    report = catchsim.read_replay(GOLDEN / f"{name}.mcap").verify()
    assert report["ok"] and report["divergence"] is None, report["text"]
    assert report["outcome"] == report["recorded_outcome"] and report["samples_compared"] > 100


def test_a_fresh_recording_verifies_bit_for_bit(tmp_path):
    path = tmp_path / "t.mcap"
    cli("run", "--planner", "sqp", "--distribution", "fig5", "--index", 2, "--record", path)
    report = catchsim.read_replay(path).verify()
    assert report["ok"] and report["bitwise"] and report["tolerance"] == 0.0


def test_cut_short_replay(tmp_path):
    data = (GOLDEN / "ds_nominal_caught.mcap").read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(catchsim.InputError) as e:
        catchsim.read_replay(cut)
    assert str(cut) in str(e.value)
    salvaged = catchsim.read_replay(cut, salvage=True)
    assert not salvaged.complete and salvaged.salvage_note
    assert 0 < len(salvaged.state["t"]) < len(catchsim.read_replay(GOLDEN / "ds_nominal_caught.mcap").state["t"])


def test_docstrings_list_the_commands_options():
    assert "latency (float, --latency)" in catchsim.Trial.__doc__
    assert "record_replays (str, --record-replays)" in catchsim.campaign.__doc__
    # run's output flags are the CLI's; a Python trial returns its series instead.
    assert not re.search(r"^\s+(record|thumbnail|json) \(", catchsim.Trial.__doc__, re.M)


def test_no_directory_is_left_half_made_by_refused_options(tmp_path):
    with pytest.raises(catchsim.InputError):
        catchsim.campaign(tmp_path / "never", throws=0)
    assert not (tmp_path / "never").exists()
    shutil.rmtree(tmp_path, ignore_errors=True)


def test_bounce_is_the_cli_bounce_and_passes_the_itf_drop_test():
    r = catchsim.bounce(ball="tennis", surface="rigid", height=2.54)
    assert r == json.loads(cli("bounce", "--ball", "tennis", "--surface", "rigid", "--height", "2.54", "--json").stdout)
    assert 1.3462 <= r["rebound_height"] <= 1.4732  # ITF Rules of Tennis, Appendix I
    assert r["penetration"] < 1e-3 and r["energy_out"] < r["energy_in"]
    shot = catchsim.bounce(speed=5.0, angle=30.0, spin=[0.0, 0.0, 0.0])
    assert 0.0 < shot["rebound_angle_deg"] < 90.0 and shot["spin"][1] > 0.0  # friction gives topspin
    with pytest.raises(catchsim.InputError, match="^ball: unknown ball 'golf'"):
        catchsim.bounce(ball="golf", height=1.0)


def test_a_plugin_planner_and_controller_run_from_python(tmp_path):
    # The example plug-in (examples/plugin): its wrapped DS is DS, its controller at scale 1 is PD.
    plugin = os.path.abspath(os.environ["CATCHSIM_EXAMPLE_PLUGIN"])
    c = catchsim.campaign(tmp_path / "c", plugin=[plugin], planner=["wrapped", "ds"], throws=4,
                          controller="scaled_pd")
    by = {}
    for r in c.records():
        by.setdefault(r.pop("planner"), []).append({k: v for k, v in r.items() if k not in MEASURED})
    assert sorted(by["wrapped"], key=lambda r: r["index"]) == sorted(by["ds"], key=lambda r: r["index"])
    assert json.loads((tmp_path / "c" / "manifest.json").read_text())["plugins"]["files"][0]["path"] == plugin
    catchsim.load_plugin(plugin)
    assert "wrapped" in catchsim.planner_spec_help() and plugin in catchsim.loaded_plugins()
    assert catchsim.Planner(catchsim.load_robot(), "wrapped").name == "wrapped(DS(0.05,0.05,0.05))"
    # A plug-in that fails in a trial: catchsim.PluginError (a RuntimeError), in Python's words.
    with pytest.raises(catchsim.PluginError, match=r"planner throws: the plug-in's own failure; .* resume=True"):
        catchsim.campaign(tmp_path / "boom", plugin=[os.environ["CATCHSIM_THROWING_PLUGIN"]], planner="throws",
                          throws=2)
    with pytest.raises(catchsim.InputError, match=r"nothing.so: plug-in: no such file"):
        catchsim.load_plugin(tmp_path / "nothing.so")


def test_step_with_an_action_drives_the_robot_through_the_actuation_and_observations_are_not_the_truth():
    model = catchsim.load_robot()
    trial = catchsim.Trial(planner="ds", profile="lab", index=2)
    q0 = trial.truth["q"].copy()
    action = np.zeros(8)
    action[0] = 0.1  # rad/s on the shoulder pan, for 0.2 s
    for _ in range(200):
        assert trial.step(action)
    moved = trial.truth["q"][0] - q0[0]
    assert 0.015 < moved < 0.021, moved  # 0.02 rad, less the lab actuation's lag and dead time
    assert np.all(np.abs(trial.truth["q"][1:] - q0[1:]) < 2e-3)
    # A command beyond a joint's speed is limited to it, as PD's are.
    action[0] = 100.0
    trial.step(action)
    assert trial.state["cmd"][0] <= model.limits[0, 2] + 1e-12
    obs, truth = trial.observation, trial.truth
    assert obs["ball_estimated"] and obs["samples"] > 0
    assert obs["ball_t"] < truth["t"]  # the lab's motion capture is late
    assert np.linalg.norm(obs["ball_p"] - truth["ball_p"]) > 1e-4
    with pytest.raises(catchsim.InputError, match=r"action\[3\] must be finite, got nan"):
        trial.step([0, 0, 0, math.nan, 0, 0, 0, 0])
    with pytest.raises(catchsim.InputError, match=r"action: expected shape \(8,\)"):
        trial.step([0, 0])
    # The planner takes over again when the action is left out.
    while trial.step():
        pass
    assert trial.result["plans"] > 0


def _without_times(record):
    return {k: v for k, v in record.items() if k not in MEASURED}


def test_a_python_planner_runs_in_trials_and_campaigns_as_a_spec_does(tmp_path):
    model = catchsim.load_robot()
    ds = catchsim.Planner(model, "ds")

    def my_ds(problem):
        p = ds.plan(problem)
        return p if p.success else None

    class AsPair:
        def plan(self, problem):
            p = ds.plan(problem)
            return (p.q_f, p.t_f) if p.success else None

    want = _without_times(catchsim.run_trial(planner="ds", index=3).result)
    assert _without_times(catchsim.run_trial(planner=my_ds, index=3).result) == want
    assert _without_times(catchsim.run_trial(planner=AsPair(), index=3).result) == want
    c = catchsim.campaign(tmp_path / "c", planner=[my_ds, "ds"], throws=4, jobs=2)
    by = {}
    for r in c.records():
        planner = r.pop("planner")
        by.setdefault(planner, {})[r["index"]] = _without_times(r)
    assert by["py_my_ds"] == by["ds"]

    def broken(problem):
        raise ValueError("no idea")

    with pytest.raises(catchsim.PluginError, match=r"python planner py_broken: .*no idea"):
        catchsim.run_trial(planner=broken)
    with pytest.raises(catchsim.PluginError, match=r"python planner py_.*: returned something that is not a Plan"):
        catchsim.run_trial(planner=lambda problem: "soon")


def test_verify_catch_and_the_feasibility_check():
    model = catchsim.load_robot()
    problem = catchsim.problem([2.0, 2.0, 1.5], [-2.3, -2.3, 3.9])
    p = catchsim.plan(problem, "ds")
    assert catchsim.verify_catch(model, problem, p.q_f, p.t_f)["ok"]
    assert catchsim.check_feasibility(model, problem, p.q_f, p.t_f) == {"ok": True, "violation": "none", "joint": -1}
    far = p.q_f.copy()
    far[0] += 0.3
    v = catchsim.verify_catch(model, problem, far, p.t_f)
    assert not v["ok"] and v["position_error"] > 0.05
    q = p.q_f.copy()
    q[2] = 10.0
    assert catchsim.check_feasibility(model, problem, q, p.t_f)["violation"] == "position_limit"
    assert catchsim.check_feasibility(model, problem, p.q_f, -1.0)["violation"] == "time"


def test_the_environments_need_gymnasium_and_say_so_before_anything_runs():
    # Without gymnasium on the path (this suite's), the import names the interpreter and the fix.
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match=r"catchsim.envs needs gymnasium, which .* cannot import: .* -m pip install gymnasium"):
            import catchsim.envs  # noqa: F401
    else:
        import catchsim.envs  # noqa: F401


def test_an_interpreter_without_numpy_is_told_at_import():
    # -S: no site-packages, so no NumPy (Debian's lives there); the package itself on the path.
    package = str(Path(catchsim.__file__).parents[1])
    out = subprocess.run([sys.executable, "-S", "-c", f"import sys; sys.path.insert(0, {package!r}); import catchsim"],
                         capture_output=True, text=True)
    assert out.returncode != 0
    assert f"catchsim needs NumPy, which this interpreter ({sys.executable}) cannot import: " \
           f"{sys.executable} -m pip install numpy" in out.stderr


def test_explain_says_why_a_trial_failed_from_a_replay_or_the_trial_options():
    e = catchsim.explain(GOLDEN / "hit_rim_calibration.mcap")
    assert (e["outcome"], e["cause"]) == ("hit_rim", "estimation_error")
    last = [p for p in e["plans"] if p["accepted"]][-1]
    assert abs(last["error"] - 0.07) < 0.01 and len(last["planned"]) == 3
    assert e["reason"].startswith("the last plan, made at 0.940 s")
    bounced = catchsim.explain(profile="lab", index=0, distribution="fig5", seed=1)
    assert (bounced["outcome"], bounced["cause"]) == ("bounced_out", "bounce_out")
    assert bounced["contact_speed"] > bounced["retention_speed"] > 0
    with pytest.raises(catchsim.InputError, match="explain: --index with a replay file|index with a replay"):
        catchsim.explain(GOLDEN / "hit_rim_calibration.mcap", index=2)


def test_a_trial_senses_by_camera_through_the_keywords():
    # A camera trial from Python as from the CLI: its detections come through the camera's latency.
    camera = json.loads((Path(catchsim.assets_dir()) / "cameras" / "d435_848x480.json").read_text())
    config = {"trial": {"sensing": "cameras", "cameras": [camera]}}
    trial = catchsim.Trial(config=config, estimator_noise=0.03)
    while trial.step():
        pass
    seen = trial.series()["observations"]
    assert len(seen["t_measured"]) > 60
    assert np.allclose(seen["t_available"] - seen["t_measured"], 0.03)
    assert trial.config["trial"]["sensing"] == "cameras"
    cli_line = json.loads(cli("run", "--config", json.dumps(config), "--estimator-noise", "0.03", "--json").stdout)
    assert decided(trial.result) == {k: v for k, v in decided(cli_line).items() if k in trial.result}
