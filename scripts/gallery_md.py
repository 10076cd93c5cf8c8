"""Writes docs/gallery.md (on stdout) from the files scripts/gallery.sh left in DIR:
presets.txt (`miga presets`), NAME.toml (`miga presets --toml NAME`), NAME.RUN.json and
NAME.RUN.log (`miga render --preset NAME --json`, stdout and stderr)."""

import json
import re
import statistics
import sys
import tomllib
from pathlib import Path

tmp, runs = Path(sys.argv[1]), int(sys.argv[2])
presets = [line.split(None, 1) for line in (tmp / "presets.txt").read_text().splitlines()]
device = "unknown device"
out = [
    "# Gallery: the paper's breads, cakes and sponges",
    "",
    "Every preset of `miga presets`, rendered by `scripts/gallery.sh` (rerun it to refresh",
    "this page) with `miga render --preset NAME --json` at the preset's own size",
    "(360×248, 128³ volume). GPU times are from timestamp queries, the median of",
    f"{runs} renders per preset, on DEVICE. The paper's Table 1 (GTX 480, 1440×990) is the",
    "source of the steps and extinction k; colours, crumb and crust are artistic choices.",
    "Each render is one frame in a fresh process, so the light pass (a 128³ light volume,",
    "64 shadow steps per voxel) runs every time; a viewer that keeps the renderer reuses it",
    "until the light or the material changes, and pays only for the march.",
    "",
]
rows = []
for name, summary in presets:
    scene = tomllib.loads((tmp / f"{name}.toml").read_text())
    frames = [json.loads((tmp / f"{name}.{r}.json").read_text()) for r in range(1, runs + 1)]
    log = (tmp / f"{name}.1.log").read_text()
    m = re.search(r"rendering \S+ on (.+) \(\d+ steps", log)
    if m:
        device = m.group(1)
    pass_ms = {}
    for f in frames:
        for p in f["passes"]:
            pass_ms.setdefault(p["name"], []).append(p["gpu_ms"])
    med = {k: statistics.median(v) for k, v in pass_ms.items()}
    total = statistics.median(f["total_gpu_ms"] for f in frames)
    rows.append((name, total, med))
    v, m_, c, r, l = (scene[k] for k in ("volume", "material", "crust", "render", "light"))
    if v["source"] == "noise":
        n = scene["noise"]
        density = (f"{n['kind']} noise, frequency {n['frequency']}, threshold {n['threshold']}, "
                   f"warp {n['warp']}, seed {v['seed']}")
    else:
        cr = scene["crumb"]
        density = (f"crumb: {cr['particles']} particles, flow `{cr['flow']}`, randomness "
                   f"{cr['randomness']}, separation {cr['separation']}, lifetimes "
                   f"{cr['lifetimes']} × weights {cr['lifetime_weights']}, seed {v['seed']}")
    crust = "none" if c["shape"] == "none" else (
        f"{c['shape']}, thickness {c['thickness']}, density {c['density']}, browning "
        f"{c['browning']} ({m_['gradient']} gradient)"
        + (f", dome {c['dome']}" if c["shape"] == "loaf" else ""))
    carve = []
    if scene.get("cut"):
        carve.append(f"{len(scene['cut'])} cut(s)")
    if scene.get("bite"):
        carve.append(f"{len(scene['bite'])} bite(s)")
    if scene["slices"]["count"] >= 2:
        carve.append(f"{scene['slices']['count']} slices, gap {scene['slices']['gap']}")
    bg = scene["image"]["background"]
    out += [
        f"## {name}",
        "",
        f"![{name}](gallery/{name}.png)",
        "",
        summary,
        "",
        f"- steps {r['steps']}, extinction k = {m_['extinction']}, shadows {r['shadows']} "
        f"({r['shadow_steps']} shadow steps, light volume {r['light_res']}³ {r['light_format']})",
        f"- volume {v['size']}³, extent {v['extent']}; {density}",
        f"- crust: {crust}",
        f"- carving: {', '.join(carve) or 'none'}",
        f"- colours (linear RGB): crumb {m_['crumb_color']}, crust {m_['crust_color']}; "
        f"ambient {m_['ambient']}, diffuse {m_['diffuse']}, specular {m_['specular']}",
        f"- light: {l['kind']}, direction {l['direction']}, intensity {l['intensity']}; "
        f"background {bg}",
        "- GPU time: " + ", ".join(f"{k} {t:.1f} ms" for k, t in med.items())
        + f", total **{total:.1f} ms**",
        "",
    ]
table = ["| preset | light pass | light ms | march ms | total GPU ms |",
         "|---|---|---:|---:|---:|"]
for name, total, med in rows:
    light = [(k, t) for k, t in med.items() if k.startswith("light")]
    kind = ", ".join(k for k, _ in light) or "–"
    lv = sum(t for _, t in light)
    table.append(f"| {name} | {kind} | {'–' if not light else f'{lv:.1f}'} | "
                 f"{med.get('march', 0):.1f} | {total:.1f} |")
text = "\n".join(out).replace("DEVICE", device)
head, body = text.split("\n## ", 1)
print(head + "\n" + "\n".join(table) + "\n\n## " + body, end="")
