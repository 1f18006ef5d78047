"""The cameras' robosuite look against robosuite itself: the same robot state (the node's home
arm, the gripper open, the base at its origin) rendered from robot0_eye_in_hand by the node's
scene (panda_mobile_render on .deps/robosuite-look) and by robosuite 1.5.2's own renderer
(bench/robosuite_eye_peer.py in .venv-robosuite). The gripper's silhouettes overlap with an IoU
of at least 0.8. Also: the scene holds only files of the manifest, each with its checksum."""

from __future__ import annotations

import hashlib
import math
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

SCENE = REPO / ".deps" / "robosuite-look" / "panda_mobile_look.xml"
ROBOSUITE_PY = Path(os.environ.get("OPENRAL_ROBOSUITE_VENV", REPO / ".venv-robosuite")) / "bin" / "python"
HOME_ARM = (0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4)
GRIPPER_BODIES = {"panda_hand", "panda_leftfinger", "panda_rightfinger"}
SIZE = 128

needs_scene = pytest.mark.skipif(not SCENE.exists(), reason="no robosuite look: bash scripts/fetch_robosuite_assets.sh")


@needs_scene
def test_the_scene_is_the_manifests_files_with_their_checksums():
    root = SCENE.parent
    rows = [line.split("\t") for line in (root / "MANIFEST.tsv").read_text().splitlines()[1:]]
    assert rows
    for sha, path, member, _, _ in rows:
        assert hashlib.sha256((root / path).read_bytes()).hexdigest() == sha, path
        assert member.startswith("robosuite/models/assets/")
    on_disk = {str(p.relative_to(root)) for p in (root / "assets").rglob("*") if p.is_file()}
    assert on_disk == {path for _, path, *_ in rows}
    referenced = {el.get("file") for el in ET.parse(SCENE).iter() if el.get("file")}
    assert referenced <= on_disk  # the scene uses nothing it did not declare


def gripper_only(scene: Path, out: Path) -> Path:
    """The scene with only the gripper's robosuite meshes drawn, on black (no skybox)."""
    tree = ET.parse(scene)
    model = tree.getroot()
    model.find("compiler").set("meshdir", str(scene.parent))
    model.find("compiler").set("texturedir", str(scene.parent))
    asset = model.find("asset")
    for t in [t for t in asset.findall("texture") if t.get("type") == "skybox"]:
        asset.remove(t)
    parents = {c: p for p in model.iter() for c in p}
    for g in model.iter("geom"):
        body = parents[g]
        if body.get("name") not in GRIPPER_BODIES or g.get("type") != "mesh":
            g.set("group", "5")
    tree.write(out)
    return out


def render_ours(build_dir: Path, model: Path, tmp: Path) -> np.ndarray:
    from PIL import Image

    csv = tmp / "home.csv"
    cols = "name,base_x,base_y,base_yaw," + ",".join(f"panda_joint{i}" for i in range(1, 8))
    csv.write_text(cols + ",panda_gripper,obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw\n"
                   "home,0,0,0," + ",".join(f"{q:.9f}" for q in HOME_ARM) + ",0.08,0.95,0,0.6,0,0,0,1\n")
    out = tmp / model.stem
    subprocess.run([str(build_dir / "sim_backend" / "tools" / "panda_mobile_render"), "--model", str(model),
                    "--states", str(csv), "--out", str(out), "--camera", "robot0_eye_in_hand", "--width", str(SIZE),
                    "--height", str(SIZE), "--shadow-size", "0", "--multisamples", "0"], check=True,
                   capture_output=True, timeout=120)
    return np.asarray(Image.open(out / "home.png").convert("RGB"))


@needs_scene
@pytest.mark.skipif(not ROBOSUITE_PY.exists(), reason="no .venv-robosuite: bash bench/setup_peers.sh")
def test_eye_in_hand_gripper_silhouette_matches_robosuites(build_dir, tmp_path):
    peer = tmp_path / "robosuite.npz"
    subprocess.run([str(ROBOSUITE_PY), str(REPO / "bench" / "robosuite_eye_peer.py"), "--arm",
                    ",".join(f"{q:.9f}" for q in HOME_ARM), "--size", str(SIZE), "--out", str(peer)],
                   check=True, capture_output=True, timeout=300)
    theirs = np.load(peer)
    ours_mask = render_ours(build_dir, gripper_only(SCENE, tmp_path / "gripper_only.xml"), tmp_path).max(axis=2) > 8
    their_mask = theirs["gripper"]
    assert their_mask.sum() > 0.02 * their_mask.size  # the fingers are in view at all
    iou = (ours_mask & their_mask).sum() / (ours_mask | their_mask).sum()
    side_by_side = np.concatenate([render_ours(build_dir, SCENE, tmp_path), theirs["rgb"]], axis=1)
    np.save(tmp_path / "side_by_side.npy", side_by_side)
    assert iou >= 0.8, f"gripper silhouette IoU {iou:.3f}"
