"""What a scientist reaches for (issue 27): numpy values in keyword scenes, the CLI's own
frames from frames(), Ctrl-C, the GIL released while a motion is built, pickling and process
pools, pandas, and the small things (aspect, writable arrays, one inline SVG, previews)."""

import copy
import os
import pickle
import signal
import struct
import threading
import time
from concurrent.futures import ProcessPoolExecutor
import multiprocessing

import numpy as np
import pytest

import rotviz
from test_rotviz import cli, decode_png, ticks_while


def test_numpy_values_and_nested_tables_make_keyword_scenes():
    scene = rotviz.Scene(
        body={"half_extents": np.array([1.0, 1.0, 0.5]), "mass": np.float64(3)},
        motion={
            "type": "torque_free",
            "euler": list(np.array([0.0, 0.3, 0.0])),
            "omega": np.array([0.6, -0.2, 2.0]),
            "duration": np.int64(10),
        },
        output={"fps": np.float32(30), "size": (np.int64(1280), np.int32(720))},
        name="ex14-symmetric-box",
    )
    preset = rotviz.Scene.preset("ex14-symmetric-box")
    assert np.array_equal(scene.simulate()["A"], preset.simulate()["A"])
    # Sub-tables and arrays of tables, as the TOML has them.
    panels = rotviz.Scene(
        body={"half_extents": [1, 1, 0.5], "mass": 3},
        motion={"type": "torque_free", "omega": [0.6, -0.2, 2.0], "duration": 2},
        figure={
            "panels": {"series": ["omega"]},
            "vector": [{"direction": np.array([1, 0, 0]), "label": "n"}],
            "style": {"theme": "dark", "body_z": {"width": np.float64(3)}},
        },
    )
    assert "[figure.panels]" in panels.toml and "[[figure.vector]]" in panels.toml
    assert "[figure.style.body_z]" in panels.toml
    with pytest.raises(TypeError, match="object"):
        rotviz.Scene(body={"half_extents": [1, 1, 1], "mass": object()}, motion={"type": "torque_free", "duration": 1})


def test_frames_are_the_command_lines_sequence(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    out = tmp_path / "seq"
    cli("render", "--preset", "euler-sweep", "--frames", "120", "--size", "96x54", "--quiet", "--out", str(out))
    theirs = [decode_png((out / f"frame_{k:05}.png").read_bytes()) for k in range(120)]
    ours = list(scene.frames(120, 96, 54))
    same = sum(np.array_equal(a, b) for a, b in zip(ours, theirs))
    assert len(ours) == 120 and same == 120, f"{same} of 120 frames match the CLI's"
    # animate() draws the same frames: its APNG's first frame is frame 0.
    apng = scene.animate("apng", 96, 54, frames=120, hold=0)
    assert np.array_equal(decode_png(apng.data), ours[0])


def test_ctrl_c_stops_a_long_animation_within_a_frame_or_two():
    scene = rotviz.Scene.preset("tennis-racket")
    # A tenth of the work, timed, says how long the whole would take (over 10 s here).
    started = time.monotonic()
    scene.animate("mp4", 640, 360, frames=60)
    whole = 10 * (time.monotonic() - started)
    assert whole > 3.0, f"the render is too quick ({whole:.1f} s) to test an interrupt"
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.animate("mp4", 640, 360, frames=600)
    stopped = time.monotonic() - started
    timer.join()
    # Stopped within a frame or two of the interrupt, not when the whole was done.
    assert stopped < min(2.5, whole / 2), f"stopped {stopped:.2f} s after the start (whole: {whole:.1f} s)"
    # The renderer is fine afterwards.
    assert scene.render(1.0, 64, 36).shape == (36, 64, 4)
    # An interrupt with the last frame is raised too, not swallowed with the finished file.
    def interrupt_at_the_end(done, total):
        if done == total:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        scene.animate("gif", 64, 36, frames=5, progress=interrupt_at_the_end)
    with pytest.raises(KeyboardInterrupt):
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        for _ in scene.frames(600, 640, 360):
            pass
    timer.join()


def test_the_gil_is_released_while_a_heavy_top_is_integrated():
    text = rotviz.Scene.preset("heavy-top").toml.replace("duration = 8.0", "duration = 400.0")
    assert "duration = 400.0" in text
    scene = rotviz.Scene.from_toml(text)
    ticks = ticks_while(lambda: scene.simulate(times=[0.0, 1.0]))
    assert ticks > 20, f"the main thread ran {ticks} times while the motion was built"


def _render_in_child(scene):
    return scene.render(2.0, 96, 54)


def test_scenes_pickle_and_render_in_a_process_pool():
    scene = rotviz.Scene.preset("euler-sweep")
    again = pickle.loads(pickle.dumps(scene))
    assert again == scene and again.name == scene.name and again.origin == "preset:euler-sweep"
    assert copy.deepcopy(scene).toml == scene.toml
    named = rotviz.Scene.from_toml(rotviz.Scene.preset("heavy-top").toml.replace('name = "heavy-top"\n', ""), "top.toml")
    assert pickle.loads(pickle.dumps(named)).name == named.name
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        images = list(pool.map(_render_in_child, [scene, scene]))
    here = scene.render(2.0, 96, 54)
    assert all(np.array_equal(image, here) for image in images)


def test_to_pandas_and_a_time_grid_of_ones_own():
    import pandas as pd  # .ci/run installs it; rotviz itself does not need it
    scene = rotviz.Scene.preset("ex14-symmetric-box")
    frame = scene.to_pandas()
    csv = cli("simulate", "--preset", "ex14-symmetric-box").decode()
    header = csv.split("\n", 1)[0].split(",")
    assert list(frame.columns) == header and len(frame) == scene.frame_count
    assert np.array_equal(frame["omega_z"].to_numpy(), scene.simulate()["omega_z"])
    times = np.linspace(0.0, 10.0, 7)
    at = scene.simulate(times=times)
    assert np.array_equal(at["t"], times) and at["A"].shape == (7, 3, 3)
    assert np.array_equal(scene.to_pandas(times=times)["t"].to_numpy(), times)
    assert len(scene.simulate(fps=2.0)["t"]) == 21
    assert isinstance(pd.DataFrame(scene.simulate(times=[0.0])["t"]), pd.DataFrame)
    with pytest.raises(ValueError, match="in order"):
        scene.simulate(times=[2.0, 1.0])
    with pytest.raises(ValueError, match="duration"):
        scene.simulate(times=[11.0])


def test_the_small_things():
    scene = rotviz.Scene.preset("euler-sweep")
    # One side keeps the scene's aspect.
    assert scene.render(1.0, width=640).shape == (360, 640, 4)
    assert scene.render(1.0, height=90).shape == (90, 160, 4)
    assert scene.size_for(width=320) == (320, 180)
    anim = scene.animate("gif", width=96, frames=3)
    assert (anim.width, anim.height) == (96, 54)
    # A writable array of the caller's own.
    pixels = scene.render(1.0, 64, 36)
    pixels[0, 0] = 0
    # The SVG is shown once: as an image, with a one-line text form.
    svg = scene.svg(1.0, 320, 180)
    assert repr(svg).startswith("<rotviz.Svg") and len(repr(svg)) < 60
    # A scene previews itself in Jupyter: a 640-pixel-wide PNG.
    png = scene._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (640, 360)
    # convert's result is typed, and Animation can be made by hand.
    assert set(rotviz.Conversion.__annotations__) <= set(rotviz.convert(euler=(1, 2, 3)))
    assert rotviz.Animation(b"GIF89a", "gif", 1, 1).content_type == "image/gif"


def test_a_rounded_or_float32_matrix_converts_with_orthonormalize():
    a = rotviz.convert(euler=(60, 40, 75), degrees=True)["matrix"]
    for rough in (a.round(6), a.astype(np.float32)):
        with pytest.raises(ValueError, match="orthonormalize=True"):
            rotviz.convert(matrix=rough)
        fixed = rotviz.convert(matrix=rough, orthonormalize=True)
        assert np.allclose(fixed["matrix"], a, atol=2e-6)
        assert np.allclose(fixed["matrix"] @ fixed["matrix"].T, np.eye(3), atol=1e-14)
    with pytest.raises(ValueError, match="reflection"):
        rotviz.convert(matrix=np.diag([1.0, 1.0, -1.0]), orthonormalize=True)


def test_rotation_in_the_spirit_of_scipys():
    R = rotviz.Rotation
    angles = np.radians([60.0, 40.0, 75.0])
    r = R.from_euler(angles)
    # The chapter's passive A = B(psi) C(theta) D(phi), as convert gives it.
    assert np.array_equal(r.as_matrix(), rotviz.convert(euler=angles)["matrix"])
    assert np.allclose(r.as_euler(), angles, atol=1e-15)
    assert np.allclose(R.from_euler((60, 40, 75), degrees=True).as_matrix(), r.as_matrix(), atol=1e-15)
    # Composition: r2 * r1 is r1 then r2; the inverse undoes; apply gives body components.
    r1, r2 = R.from_euler((0.3, 0.0, 0.0)), R.from_euler((0.5, 0.0, 0.0))
    assert np.allclose((r2 * r1).as_euler(), (0.8, 0.0, 0.0), atol=1e-15)
    assert np.allclose((r.inv() * r).as_matrix(), np.eye(3), atol=1e-15)
    v = np.array([1.0, 2.0, 3.0])
    assert np.allclose(r.apply(v), r.as_matrix() @ v)
    assert np.allclose(r.inv().apply(r.apply(np.stack([v, 2 * v]))), np.stack([v, 2 * v]))
    # Axis–angle, Euler parameters and Cayley–Klein round trips.
    axis, chi = r.as_axis_angle()
    assert np.allclose(R.from_axis_angle(axis, chi).as_matrix(), r.as_matrix(), atol=1e-14)
    assert np.allclose(R.from_euler_parameters(r.as_euler_parameters()).as_matrix(), r.as_matrix(), atol=1e-14)
    ck = r.as_cayley_klein()
    assert abs(ck["alpha"] * ck["delta"] - ck["beta"] * ck["gamma"] - 1) < 1e-14
    # Another convention, and scipy (active: its matrix is A transposed).
    zyx = r.as_euler("zyx-active")
    assert np.allclose(R.from_euler(zyx, "zyx-active").as_matrix(), r.as_matrix(), atol=1e-14)
    from scipy.spatial.transform import Rotation as scipy_rotation  # .ci/run installs scipy
    theirs = scipy_rotation.from_euler("ZXZ", angles)
    assert np.allclose(r.to_scipy().as_matrix(), theirs.as_matrix(), atol=1e-15)
    assert np.allclose(R.from_scipy(theirs).as_matrix(), r.as_matrix(), atol=1e-15)
    assert np.allclose(r.to_scipy().apply(v), r.inv().apply(v), atol=1e-14)
    assert pickle.loads(pickle.dumps(r)) == r
    assert "φ=60°" in repr(r)


def test_progress_sheets_and_plots(tmp_path, capsys):
    scene = rotviz.Scene.preset("euler-sweep")
    calls = []
    scene.animate("gif", 96, 54, frames=12, progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (12, 12) and [d for d, _ in calls] == sorted(d for d, _ in calls)
    seen = []
    list(scene.frames(10, 64, 36, progress=lambda done, total: seen.append(done)))
    assert seen == list(range(1, 11))
    # progress=True without tqdm: one line on stderr; False: nothing.
    scene.animate("gif", 96, 54, frames=4, progress=True)
    assert "4/4 frames" in capsys.readouterr().err or __import__("importlib").util.find_spec("tqdm")
    scene.animate("gif", 96, 54, frames=60, progress=False)
    assert capsys.readouterr().err == ""
    # An exception from the callback stops the render and is raised.
    def stop(done, total):
        if done == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        scene.animate("gif", 96, 54, frames=40, progress=stop)
    # Contact sheets and plots: the CLI's bytes.
    sheet = scene.sheet(3, 2, width=160, height=90)
    path = tmp_path / "cli-sheet.png"
    cli("render", "--preset", "euler-sweep", "--sheet", "3x2", "--size", "160x90", "--quiet", "--out", str(path))
    assert bytes(sheet) == path.read_bytes() and sheet._repr_png_()[:4] == b"\x89PNG"
    scene.sheet(3, 2, str(tmp_path / "ours-sheet.svg"), 160, 90)
    cli("render", "--preset", "euler-sweep", "--sheet", "3x2", "--size", "160x90", "--quiet", "--out", str(tmp_path / "cli-sheet.svg"))
    assert (tmp_path / "ours-sheet.svg").read_bytes() == (tmp_path / "cli-sheet.svg").read_bytes()
    box = rotviz.Scene.preset("ex14-symmetric-box")
    plot = box.plot(["omega", "energy"])
    cli("plot", "--preset", "ex14-symmetric-box", "--series", "omega,energy", "--out", str(tmp_path / "cli-plot.png"))
    assert bytes(plot) == (tmp_path / "cli-plot.png").read_bytes()
    with pytest.raises(ValueError, match="series"):
        box.plot(["spin"])


def test_the_example_notebook_runs():
    # .ci/run installs nbclient and ipykernel; the notebook asserts what it shows.
    import nbclient
    import nbformat

    from test_rotviz import ROOT

    notebook = nbformat.read(str(ROOT / "examples" / "scientist.ipynb"), as_version=4)
    nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3").execute()
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    kinds = {k for o in outputs for k in o.get("data", {})}
    assert {"image/png", "text/html"} <= kinds, kinds


def test_importing_and_rendering_leave_the_environment_alone():
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    code = (
        "import os, rotviz\n"
        "assert 'XDG_RUNTIME_DIR' not in os.environ, 'set by import'\n"
        "rotviz.Scene.preset('euler-sweep').render(1.0, 64, 36)\n"
        "assert 'XDG_RUNTIME_DIR' not in os.environ, 'set by a render'\n"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "XDG_RUNTIME_DIR" not in out.stderr, out.stderr


def test_a_gimbal_is_a_figure_table_like_any_other(tmp_path):
    # figure={"gimbal": {...}} is [figure.gimbal]: the same still as the command line draws
    # from the same scene file, and a different one from the scene without the rings.
    keys = dict(
        body={"half_extents": [1.0, 0.55, 0.12], "mass": 1},
        motion={"type": "rotations", "steps": [["z", 30.0], ["y′", -90.0]], "duration": 6},
        output={"size": [320, 180]},
    )
    gimbal = rotviz.Scene(**keys, figure={"gimbal": {"convention": "zyx", "lock_warning_deg": 5}})
    assert "[figure.gimbal]" in gimbal.toml
    plain = rotviz.Scene(**keys)
    gimbal.still(5.9, str(tmp_path / "gimbal.png"))
    plain.still(5.9, str(tmp_path / "plain.png"))
    (tmp_path / "gimbal.toml").write_text(gimbal.toml)
    cli("render", str(tmp_path / "gimbal.toml"), "--still", "5.9", "--quiet", "--out", str(tmp_path / "cli.png"))
    ours = decode_png((tmp_path / "gimbal.png").read_bytes())
    assert np.array_equal(ours, decode_png((tmp_path / "cli.png").read_bytes()))
    assert not np.array_equal(ours, decode_png((tmp_path / "plain.png").read_bytes()))
    with pytest.raises(rotviz.SceneError, match="figure.gimbal.convention"):
        rotviz.Scene(**keys, figure={"gimbal": {"convention": "zzx"}})
