"""A lecture's worth of rotviz from Python: the Euler sweep as an inline animation, and the
torque-free ω(t) of Example 14 plotted with matplotlib from simulate().

    python examples/lecture.py OUT_DIR

In Jupyter, the last expression of a cell, `sweep`, shows the animation inline.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import rotviz  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# Theorem 2: φ, then θ about the line of nodes, then ψ about z′.
sweep = rotviz.Scene.preset("euler-sweep").animate("mp4", width=640, height=360)
(out / "sweep.html").write_text(sweep._repr_html_())  # what a notebook cell shows

# Example 14: a symmetric box; ω precesses about z′ at n(I3 − I1)/I1.
box = rotviz.Scene.preset("ex14-symmetric-box")
states = box.simulate()
fig, ax = plt.subplots(figsize=(6, 3))
for i, label in enumerate(["ω₁", "ω₂", "ω₃"]):
    ax.plot(states["t"], states["omega"][:, i], label=label)
ax.set_xlabel("t / s")
ax.set_ylabel("ω in body axes / rad s⁻¹")
ax.legend()
fig.tight_layout()
fig.savefig(out / "omega.png", dpi=100)
box.still(2.0, str(out / "box.png"), width=640, height=360)
print(f"wrote {out / 'sweep.html'}, {out / 'omega.png'}, {out / 'box.png'}")
