"""The cameras section: render time per frame (bench_camera_render.cpp), decoding an image in
Python, and the node's tick lateness and frame delivery with cameras on and off
(bench/camera_bench.py)."""

from __future__ import annotations

import camera_bench
import cpp_bench

from sections.context import Run


def run(ctx: Run) -> dict:
    row = ctx.table.row
    seconds, pairs = (5.0, 1) if ctx.quick else (10.0, 8)
    render = cpp_bench.results(ctx.build / "bench" / "bench_camera_render", "30")
    decode = camera_bench.decode_cost()
    node = camera_bench.measure(ctx.build, ctx.domain + 7, seconds, pairs)
    for d in decode:
        row(f"decode {d['width']}x{d['height']} rgb8 image in Python", f"{d['image_bytes_ms']:.3f} ms (ImageBytes_)",
            f"{d['generated_ms']:.2f} ms (generated Image_)")
    for r in render:
        row(f"render {r.get('scene', 'primitive')} {r['width']}x{r['height']}, {r['quality']}",
            f"{r['median_ms']:.1f} ms (p90 {r['p90_ms']:.1f})", f"GL {r['gl']}")
    for key, r in node.items():
        cams = r["per_camera"]
        row(f"cameras {key}: lateness p50/p99, node CPU", f"{r['lateness_p50_us']:.0f} / {r['lateness_p99_us']:.0f} us, "
            f"{r['node_cpu_pct']:.0f} %", ", ".join(f"{c['frames_per_s']:.1f} fps, {c['delivered_pct']:.1f} % delivered"
                                                     for c in cams) or "off")
    for what, ratio in camera_bench.goal_ratios(node):
        row(f"cameras on vs off, 20 Hz, {what}: lateness p99", f"{ratio:.2f}x",
            f"goal <= {camera_bench.GOAL_RATIO}x ({pairs} interleaved pairs pooled)",
            "met" if ratio <= camera_bench.GOAL_RATIO else "NOT met")
    delivered = min(c["delivered_pct"] for c in node["20Hz_cams20"]["per_camera"])
    row("frames delivered, 2 x 128² at 20 Hz", f"{delivered:.1f} %", "goal >= 95 %", "met" if delivered >= 95 else "NOT met")
    return {"cameras": {"render": render, "decode": decode, "node": node}}
