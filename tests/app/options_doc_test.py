#!/usr/bin/python3
"""The option tables in docs/scenes.md are what `mvrp options` prints from the declarations
(util/options.h): a key, default, range or meaning changed in the code and not in the docs fails
here. Also checks the tables against the estimator's own parser: every key listed for the
estimator is accepted by `--set estimator.KEY=DEFAULT`, and a value outside the listed range of an
integer key is refused. The render, camera, prior and boom keys are not declared that way yet:
every key `mvrp scene` prints for them, on every shipped scene, must at least be named in
docs/scenes.md or docs/renderer.md.

    /usr/bin/python3 tests/app/options_doc_test.py MVRP_EXE
"""
import json
import os
import re
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import gen_option_docs  # noqa: E402

MVRP = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")


def mvrp(*args):
    return subprocess.run([MVRP, *args], capture_output=True, text=True, cwd=ROOT)


class OptionsDoc(unittest.TestCase):
    def test_docs_hold_the_generated_tables(self):
        tables = mvrp("options").stdout
        with open(gen_option_docs.DOC, encoding="utf-8") as f:
            doc = f.read()
        self.assertIn("| `t1_px` |", tables)
        self.assertIn("| `fit_radius` |", tables)
        self.assertEqual(doc, gen_option_docs.splice(doc, tables),
                         "docs/scenes.md's option tables differ from `mvrp options`: run "
                         "/usr/bin/python3 scripts/gen_option_docs.py")

    def test_estimator_rows_are_what_the_loader_accepts(self):
        tables = mvrp("options").stdout
        section = tables.split("### `detectors:`")[0]
        rows = re.findall(r"^\| `(\w+)` \| ([^|]+) \| ([^|]+) \|", section, re.M)
        self.assertGreater(len(rows), 15)
        for key, default, rng in rows:
            r = mvrp("scene", "--set", f"estimator.{key}={default.strip()}")
            self.assertEqual(r.returncode, 0, f"{key}={default}: {r.stderr}")
            m = re.match(r">= (\S+) and <= (\S+), whole", rng.strip())
            if m:  # one past the upper bound is refused, with the key named
                r = mvrp("scene", "--set", f"estimator.{key}={float(m.group(2)) + 1:g}")
                self.assertEqual(r.returncode, 2, key)
                self.assertIn(key, r.stderr)

    def test_every_resolved_scene_key_is_documented(self):
        docs = ""
        for page in ("scenes.md", "renderer.md"):
            with open(os.path.join(ROOT, "docs", page), encoding="utf-8") as f:
                docs += f.read()
        keys = set()

        def walk(d, prefix):
            for k, v in d.items():
                keys.add(prefix + k)
                if isinstance(v, dict):
                    walk(v, prefix + k + ".")
                if isinstance(v, list) and v and isinstance(v[0], dict):
                    for x in v:
                        walk(x, prefix + k + "[].")

        scenes = sorted(f for f in os.listdir(os.path.join(ROOT, "scenes")) if f.endswith(".yaml"))
        for name in scenes:
            r = mvrp("scene", os.path.join("scenes", name))
            self.assertEqual(r.returncode, 0, r.stderr)
            scene = json.loads(r.stdout)
            for section in ("camera", "prior", "render", "boom"):
                walk(scene[section], section + ".")
        missing = [k for k in sorted(keys)
                   if not re.search(r"[`{ ,(]" + re.escape(k.split(".")[-1]) + r"[`},: )]", docs)]
        self.assertGreater(len(keys), 60)
        self.assertEqual(missing, [], "scene keys that docs/scenes.md and renderer.md do not name")


if __name__ == "__main__":
    unittest.main()
