"""Fuzz riskplan's Python readers with atheris (libFuzzer for Python); targets in readers.py.

    python tests/fuzz/py/fuzz_readers.py corpus DIR        # the seed corpus: run the pipeline once
    python tests/fuzz/py/fuzz_readers.py brief [--seconds S] [--per-target] [--corpus DIR] [--targets a,b]
    python tests/fuzz/py/fuzz_readers.py fuzz TARGET|all [libFuzzer options] [CORPUS_DIR ...]

``brief`` fuzzes every target for S seconds (default 30) in one process (the target ``all``: an
input's first byte picks the reader), or each in its own process for S seconds with
``--per-target``, seeded from the shipped files and the corpus (made under build/fuzz-py/corpus
when missing, reused after). It exits 1 when an input raised an error its reader does not
document (saved as build/fuzz-py/<target>/crash-*; add it to
tests/py/hardening/test_hardening_readers.py). For hours: ``brief --per-target --seconds 3600``,
or ``fuzz TARGET -max_total_time=...`` with a corpus folder that keeps what it finds.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import readers  # noqa: E402  (beside this file)

BUILD = os.path.join(str(readers.REPO), "build", "fuzz-py")

# A tetrahedron in the three mesh formats the Python reader takes (seeds of the mesh target).
_TETRA = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def _meshes(folder: str) -> None:
    import struct

    with open(os.path.join(folder, "tetra.obj"), "w") as f:
        f.write("".join(f"v {x} {y} {z}\n" for x, y, z in _TETRA))
        f.write("".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in _FACES))
    with open(os.path.join(folder, "tetra_ascii.stl"), "w") as f:
        f.write("solid tetra\n")
        for face in _FACES:
            f.write("facet normal 0 0 0\nouter loop\n" + "".join(
                "vertex {} {} {}\n".format(*_TETRA[i]) for i in face) + "endloop\nendfacet\n")
        f.write("endsolid tetra\n")
    with open(os.path.join(folder, "tetra_binary.stl"), "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(_FACES)))
        for face in _FACES:
            f.write(struct.pack("<12fH", 0, 0, 0, *[c for i in face for c in _TETRA[i]], 0))


def make_corpus(folder: str) -> None:
    """Run the pipeline once on the test suite's small scenario (tests/py/conftest.py), and
    calibrate its model with 2 runs per edge, into ``folder``; add the mesh seeds."""
    spec = importlib.util.spec_from_file_location("_conftest", os.path.join(str(readers.REPO), "tests", "py",
                                                                            "conftest.py"))
    conftest = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conftest)
    from riskplan import calibrate
    from riskplan.pipeline import run

    os.makedirs(folder, exist_ok=True)
    sc = os.path.join(folder, "small_gap.yaml")
    with open(sc, "w", encoding="utf-8") as f:
        f.write(conftest.SMALL_SCENARIO)
    run.run(sc, run.RunOptions(workers=1, runs=2, out=os.path.join(folder, "out")))
    doc = calibrate.calibrate(sc, os.path.join(folder, "out", "model"), runs=2, workers=1, folder=folder)
    calibrate.write(os.path.join(folder, "edge_probabilities.json"), doc)
    _meshes(folder)


def _corpus(folder: str) -> str:
    done = os.path.join(folder, ".complete")
    if not os.path.exists(done):
        shutil.rmtree(folder, ignore_errors=True)
        make_corpus(folder)
        open(done, "w").close()
    return folder


def fuzz(name: str, argv) -> None:
    """atheris on one target (never returns; libFuzzer exits)."""
    import atheris

    import riskplan  # noqa: F401  (the package and the C++ modules: not instrumented, to start faster)

    with atheris.instrument_imports(include=["riskplan"]):
        import riskplan.artifacts  # noqa: F401
        import riskplan.calibrate  # noqa: F401
        import riskplan.export  # noqa: F401
        import riskplan.pipeline.stages  # noqa: F401
        import riskplan.refine  # noqa: F401
        import riskplan.scenario  # noqa: F401
    folder = tempfile.mkdtemp(prefix=f"riskplan-fuzz-{name}-")
    targets = readers.targets()
    order = sorted(targets)

    def one(data: bytes) -> None:
        if name == ALL:  # the first byte picks the target, the rest is its input
            if not data:
                return
            target, data = targets[order[data[0] % len(order)]], data[1:]
        else:
            target = targets[name]
        exc = readers.run_one(target, data, folder)
        if exc is not None:
            raise exc

    atheris.Setup([sys.argv[0], *argv], one)
    atheris.Fuzz()


#: The combined target: every reader in one process (one start-up), the input's first byte choosing it.
ALL = "all"


def _run(name: str, seeds, seconds: float) -> bool:
    """Fuzz ``name`` for ``seconds`` from the seed files ``seeds`` ((prefix, path) pairs); True when
    it found nothing."""
    work = os.path.join(BUILD, name)
    folder = os.path.join(work, "seeds")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    for i, (prefix, f) in enumerate(seeds):
        with open(f, "rb") as src, open(os.path.join(folder, f"seed{i}"), "wb") as dst:
            dst.write(prefix + src.read())
    t0 = time.time()
    p = subprocess.run([sys.executable, __file__, "fuzz", name, f"-max_total_time={int(seconds)}", "-timeout=20",
                        "-rss_limit_mb=3072", "-max_len=262144", f"-artifact_prefix={work}/", folder],
                       capture_output=True, text=True)
    runs = [line.split()[1] for line in p.stderr.splitlines() if line.startswith("Done ")]
    status = "ok" if p.returncode == 0 else f"FINDING (exit {p.returncode})"
    print(f"{name}: {status}, {len(seeds)} seeds, {runs[-1] + ' inputs, ' if runs else ''}"
          f"{time.time() - t0:.1f} s")
    if p.returncode != 0:
        print(p.stderr[-3000:], file=sys.stderr)
    return p.returncode == 0


def brief(seconds: float, corpus: str, names, per_target: bool) -> int:
    corpus = _corpus(corpus)
    order = sorted(readers.targets())
    found = []
    seeds = {}
    for name in names:
        seeds[name] = readers.seed_files(readers.targets()[name], corpus)
        if not seeds[name]:
            print(f"{name}: no seed files (corpus {corpus})", file=sys.stderr)
            found.append(name)
    if per_target:
        found += [n for n in names if seeds[n] and not _run(n, [(b"", f) for f in seeds[n]], seconds)]
    elif not _run(ALL, [(bytes([order.index(n)]), f) for n in names for f in seeds[n]], seconds):
        found.append(ALL)
    if found:
        print(f"findings or errors in: {', '.join(found)} (inputs in {BUILD}/<target>/; with '{ALL}', the first "
              f"byte picks the target: index into {order})", file=sys.stderr)
    return 1 if found else 0


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "fuzz":
        fuzz(sys.argv[2], sys.argv[3:])
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("corpus", help="make the seed corpus in DIR")
    c.add_argument("dir")
    b = sub.add_parser("brief", help="run every target briefly")
    b.add_argument("--seconds", type=float, default=30.0, help="seconds of fuzzing (per target with --per-target)")
    b.add_argument("--per-target", action="store_true", help="each target in its own process, --seconds each")
    b.add_argument("--corpus", default=os.path.join(BUILD, "corpus"))
    b.add_argument("--targets", default=",".join(readers.targets()))
    a = ap.parse_args()
    if a.command == "corpus":
        make_corpus(a.dir)
        return 0
    names = [n for n in a.targets.split(",") if n]
    unknown = [n for n in names if n not in readers.targets()]
    if unknown:
        ap.error(f"unknown targets {unknown}; known: {', '.join(readers.targets())}")
    return brief(a.seconds, a.corpus, names, a.per_target)


if __name__ == "__main__":
    sys.exit(main())
