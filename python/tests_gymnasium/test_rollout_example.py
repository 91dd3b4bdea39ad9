"""examples/gymnasium_rollout.py runs with the pinned gymnasium, prints each policy's rate over the
episodes it flew, and saves DS's last frame as the images it says."""
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "gymnasium_rollout.py"


def test_the_rollout_example_prints_three_policies_and_saves_the_last_frame(tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLE), "--episodes", "4", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert [line.split()[:2] for line in lines[:3]] == [
        ["catchsim/JointVelocity-v0", "random"], ["catchsim/CatchPoint-v0", "random"], ["catchsim/CatchPoint-v0", "ds"]]
    for line in lines[:3]:
        caught, of, total = line.split()[2:5]
        assert of == "of" and total == "4" and 0 <= int(caught) <= 4
        # The outcomes listed add up to the episodes.
        counts = [int(part.split()[-1]) for part in line.split(";")[1].split(",")]
        assert sum(counts) == 4
    rgb = np.load(tmp_path / "last_frame_rgb_array.npy")
    depth = np.load(tmp_path / "last_frame_depth_array.npy")
    assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8 and depth.shape == (240, 320)
    assert "last frame of DS's episode 0" in lines[3]
