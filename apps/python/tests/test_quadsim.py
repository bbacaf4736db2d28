"""The Python bindings (issue 13): a scenario run from Python gives the metrics of `quadsim run`;
the step-wise environment driven by the built-in law's actions reproduces a CLI flight; a
Python law flies the set point; a study runs; bad input raises InputError."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

import quadsim

QUIET = ["video.enabled=false", "figures.enabled=false"]


def cli_run(quadsim_cli, scenario, overrides, out):
    args = [quadsim_cli, "run", scenario, "--quiet", "--no-video", "--out", str(out)]
    for o in overrides:
        args += ["--set", o]
    subprocess.run(args, check=True, timeout=120)
    with open(os.path.join(str(out), "metrics.json")) as f:
        return json.load(f)


DETERMINISTIC = ("status", "status_time", "status_reason", "t_end", "iae", "ise", "itae", "itse",
                 "chattering", "rotor", "rise_time", "settling_time", "overshoot", "controller",
                 "mass")


def test_run_gives_the_metrics_of_quadsim_run(scenarios, quadsim_cli, tmp_path):
    path = os.path.join(scenarios, "circle.yaml")
    overrides = QUIET + ["duration=3"]
    cli = cli_run(quadsim_cli, path, overrides, tmp_path / "cli")
    r = quadsim.run(quadsim.load_scenario(path, overrides))
    assert r.status == "ok"
    # every deterministic field equal, exactly (same code, same inputs: no tolerance)
    for k in DETERMINISTIC:
        assert r.metrics.get(k) == cli.get(k), k
    assert set(quadsim.TIMESERIES_COLUMNS) <= set(r.timeseries)
    x = r.timeseries["x"]
    assert isinstance(x, np.ndarray) and x.shape == (3001,)
    assert r.timeseries["t"][-1] == pytest.approx(3.0)


def test_step_env_driven_by_the_built_in_law_reproduces_a_cli_flight(scenarios, quadsim_cli,
                                                                      tmp_path):
    # Euler integration: one controller evaluation per step, so holding the law's action over
    # the step is exactly what `quadsim run` does (with RK4 the law runs at every stage).
    path = os.path.join(scenarios, "setpoint.yaml")
    overrides = QUIET + ["duration=2", "integrator=euler"]
    cli_run(quadsim_cli, path, overrides, tmp_path / "cli")
    with open(tmp_path / "cli" / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    env = quadsim.Env(quadsim.load_scenario(path, overrides), action="wrench")
    obs, info = env.reset(seed=1)
    assert obs.shape == (20,) and info["t"] == 0.0
    names = env.observation_names
    worst = 0.0
    for k, row in enumerate(rows):
        for i, n in enumerate(names[:12]):
            worst = max(worst, abs(obs[i] - float(row[n])))
        if k + 1 == len(rows):
            break
        obs, reward, terminated, truncated, info = env.step(env.law_action())
        assert not terminated
        assert reward <= 0.0
    assert truncated
    # timeseries.csv holds every digit (17 significant). Measured: the two flights agree to
    # 4e-12 (m, m/s, rad, rad/s) after 2000 steps; the first difference is one ulp in a torque
    # at the second step (the law inside the run and law_action outside the step do not see
    # every input bit for bit the same way), so 1e-9 (a thousandth of a micrometre) is the bound:
    # a wrong action, state or allocation shows as 1e-4 or more within the first steps.
    assert worst <= 1e-9


class PdLaw:
    """A PD cascade written in Python: position PD to a commanded acceleration, small-angle
    desired roll and pitch, attitude PD to torques."""
    name = "py_pd"
    output = "wrench"

    def __init__(self, vehicle, kp=4.0, kd=3.0, kp_att=400.0, kd_att=40.0):
        self.m, self.g = vehicle["mass"], vehicle["gravity"]
        self.inertia = np.asarray(vehicle["inertia"])
        self.kp, self.kd, self.kp_att, self.kd_att = kp, kd, kp_att, kd_att

    def compute(self, x, r):
        a = r["acceleration"] - self.kd * (x["velocity"] - r["velocity"]) \
            - self.kp * (x["position"] - r["position"])
        phi, theta = x["euler"][0], x["euler"][1]
        thrust = self.m * (self.g + a[2]) / max(np.cos(phi) * np.cos(theta), 0.1)
        s, c = np.sin(r["yaw"]), np.cos(r["yaw"])
        g = self.g + a[2]
        des = np.array([(a[0] * s - a[1] * c) / g, (a[0] * c + a[1] * s) / g, r["yaw"]])
        e = x["euler"] - des
        e[2] = np.remainder(e[2] + np.pi, 2 * np.pi) - np.pi
        tau = self.inertia * (-self.kp_att * e - self.kd_att * x["body_rates"])
        return [thrust, tau[0], tau[1], tau[2]]


def test_a_python_law_flies_the_set_point(scenarios):
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), QUIET + ["duration=10"])
    vehicle = quadsim.Env(s).vehicle()
    r = quadsim.run(s, law=PdLaw(vehicle))
    assert r.status == "ok"
    assert r.metrics["controller"] == "py_pd"
    ts = r.timeseries
    err = np.sqrt((ts["x"] - ts["x_des"]) ** 2 + (ts["y"] - ts["y_des"]) ** 2 +
                  (ts["z"] - ts["z_des"]) ** 2)
    # the PD (poles at -1, -2 1/s in position) settles within 5 s: the last 2 s within 2 cm
    assert err[-2000:].max() < 0.02


class StopsAt:
    """The PD law until t = 0.05 s, then raises `exc` from compute."""
    name = "stops"

    def __init__(self, vehicle, exc):
        self.pd, self.exc = PdLaw(vehicle), exc

    def compute(self, x, r):
        if x["t"] >= 0.05:
            raise self.exc
        return self.pd.compute(x, r)


@pytest.mark.parametrize("exc", [KeyboardInterrupt(), SystemExit(3)])
def test_ctrl_c_or_sys_exit_in_a_python_law_propagates(scenarios, exc):
    # given a law that raises KeyboardInterrupt or SystemExit mid-flight
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), QUIET + ["duration=1"])
    law = StopsAt(quadsim.Env(s).vehicle(), exc)
    # then quadsim.run raises it again (before: a Run with status "error")
    with pytest.raises(type(exc)):
        quadsim.run(s, law=law)
    # and any other exception is still a failed flight
    r = quadsim.run(s, law=StopsAt(quadsim.Env(s).vehicle(), ValueError("bad gain")))
    assert r.status == "error"
    assert "bad gain" in r.error


def test_a_python_law_in_the_step_env_flies_the_set_point(scenarios):
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), QUIET + ["duration=8"])
    env = quadsim.Env(s, action="wrench")
    law = PdLaw(env.vehicle())
    obs, info = env.reset()
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(law.compute(info["state"],
                                                                        info["reference"]))
        done = terminated or truncated
    assert truncated and not terminated
    assert np.linalg.norm(obs[0:3] - obs[16:19]) < 0.05


def test_rotor_actions(scenarios):
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), QUIET + ["duration=1"])
    env = quadsim.Env(s, action="rotors")
    obs, _ = env.reset()
    v = env.vehicle()
    hover = v["mass"] * v["gravity"] / (4 * v["k_t"])
    for _ in range(100):
        obs, _, terminated, _, _ = env.step([1.1 * hover] * 4)
    assert not terminated
    assert obs[2] > 0.0 and obs[5] > 0.0  # more than the weight: it climbs


def test_a_study_runs(tmp_path, scenarios):
    base = tmp_path / "base.yaml"
    base.write_text("duration: 1\nvideo: {enabled: false}\nfigures: {enabled: false}\n")
    study = tmp_path / "sweep.yaml"
    study.write_text("base: base.yaml\nplant: analytic\nfigures: false\ngrid: {mass: [1, 2]}\n")
    rows, text = quadsim.sweep(str(study), threads=2)
    assert [r["label"] for r in rows] == ["mass=1", "mass=2"]
    assert all(r["status"] == "ok" for r in rows)
    assert text.startswith("run,label,mass")


def test_bad_input_raises_input_error(scenarios):
    with pytest.raises(quadsim.InputError, match=r"circle.yaml: --set duration=-1: key 'duration'"):
        quadsim.load_scenario(os.path.join(scenarios, "circle.yaml"), ["duration=-1"])
    with pytest.raises(ValueError):
        quadsim.Env(quadsim.load_scenario(os.path.join(scenarios, "circle.yaml")), action="x")


def alias_bomb(indent=""):
    """Ten nested anchors of nine aliases each: 421 bytes, 9^10 nodes once expanded."""
    lines = [indent + "a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdefghi", "bcdefghij"):
        lines.append(indent + name + ": &" + name + " [" + ", ".join(["*" + prev] * 9) + "]")
    return "\n".join(lines) + "\n"


def run_child(code, *args):
    """Runs `code` in a fresh interpreter killed after 60 s (load_scenario holds the GIL, so a
    hang cannot be interrupted from this process): a hang fails the test, never blocks it."""
    import sys
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=60)


ALIAS_CHILD = """
import sys, quadsim
try:
    if sys.argv[1] == "sweep":
        quadsim.sweep(sys.argv[2], threads=1)
    else:
        quadsim.load_scenario(sys.argv[2], sys.argv[3:])
except quadsim.InputError as e:
    print(e)
    sys.exit(2)
"""


def test_an_alias_bomb_is_refused_not_expanded(tmp_path, scenarios):
    # issue 21 item 1: the key check expanded every alias and spun for ever, holding the GIL
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text("duration: 1\nx:\n" + alias_bomb("  "))
    r = run_child(ALIAS_CHILD, "load", str(bomb))
    assert r.returncode == 2, r.stdout + r.stderr
    assert "bomb.yaml:9: key 'x.g': aliases" in r.stdout
    flow = "{" + alias_bomb().strip().replace("\n", ", ") + "}"
    r = run_child(ALIAS_CHILD, "load", os.path.join(scenarios, "setpoint.yaml"), "x=" + flow)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "key 'x.g': aliases" in r.stdout
    study = tmp_path / "sweep.yaml"
    study.write_text("base: bomb.yaml\nplant: analytic\n")
    r = run_child(ALIAS_CHILD, "sweep", str(study))
    assert r.returncode == 2, r.stdout + r.stderr
    assert "bomb.yaml:9: key 'x.g': aliases" in r.stdout


class NanLaw(PdLaw):
    """The PD law until t = 0.5 s, then NaN: a law that fails mid-flight."""
    name = "py_nan"

    def compute(self, x, r):
        if x["t"] >= 0.5:
            return [float("nan")] * 4
        return PdLaw.compute(self, x, r)


def test_a_python_law_returning_nan_ends_diverged_naming_the_law(scenarios):
    # The C ABI's rule (docs/own-law.md): a non-finite command ends the flight `diverged` at that
    # step, the reason naming the law. (It used to fall, the command zeroed, and end "crashed:
    # sank below the ground".) The law sees t = 0.5 s first at the start of step 500 (RK4's
    # stages of step 499 reach t = 0.499 + dt = 0.5 s at its last stage: that step's end).
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), QUIET + ["duration=2"])
    r = quadsim.run(s, law=NanLaw(quadsim.Env(s).vehicle()))
    assert r.status == "diverged"
    reason = r.metrics["status_reason"]
    assert "Python law 'py_nan'" in reason and "non-finite" in reason, reason
    assert r.metrics["status_time"] == pytest.approx(0.499, abs=1e-9)  # that step's start


def _wind_obs(env, seed, steps=300):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, _, terminated, _, info = env.step(env.law_action())
        assert not terminated
        out.append(obs)
    return np.array(out)


def test_env_reset_with_a_seed_reseeds_the_wind(scenarios):
    # Gauss-Markov wind (random, seeded by the scenario's seed, 1): reset(seed=N) flies the wind
    # of seed N. Given two seeds other than the scenario's own, the flights differ; the same
    # seed again gives the same flight bit for bit; and seed N is `--set seed=N`'s wind.
    path = os.path.join(scenarios, "setpoint.yaml")
    wind = "wind={type: gauss_markov, sigma: [2, 2, 1], tau: 0.2}"
    s = quadsim.load_scenario(path, QUIET + ["duration=1", wind])
    assert s.seed == 1
    env = quadsim.Env(s, action="wrench")
    a = _wind_obs(env, 5)
    b = _wind_obs(env, 6)
    assert np.abs(a - b).max() > 1e-6
    assert np.array_equal(a, _wind_obs(env, 5))
    direct = quadsim.Env(quadsim.load_scenario(path, QUIET + ["duration=1", wind, "seed=5"]),
                         action="wrench")
    assert np.array_equal(a, _wind_obs(direct, None))


def test_a_path_with_a_nul_byte_and_negative_threads_are_refused(tmp_path, scenarios):
    # issue 21 item 6: the NUL cut the path short (another file was read); threads=-5 was taken
    path = os.path.join(scenarios, "circle.yaml")
    with pytest.raises(quadsim.InputError, match="NUL byte"):
        quadsim.load_scenario(path + "\0.txt")
    study = tmp_path / "sweep.yaml"
    study.write_text("base: " + path + "\nplant: analytic\n")
    with pytest.raises(quadsim.InputError, match=r"key 'threads': must be >= 0"):
        quadsim.sweep(str(study), threads=-5)


def test_override_paths_resolve_against_the_working_folder(tmp_path, scenarios, monkeypatch):
    # issue 21 item 8: as on the command line, a path in an override is the caller's
    (tmp_path / "g.yaml").write_text("controller: bsmc\nc_x: 2\n")
    monkeypatch.chdir(tmp_path)
    s = quadsim.load_scenario(os.path.join(scenarios, "setpoint.yaml"), ["gains=g.yaml"])
    assert s.controller == "bsmc"  # apps/scenarios/g.yaml does not exist: it read ./g.yaml
