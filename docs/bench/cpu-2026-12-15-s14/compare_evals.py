"""python compare_evals.py A/eval.json B/eval.json: whether two evaluations' results agree, and by how much."""
import json
import sys


def numbers(x, at=""):
    if isinstance(x, dict):
        for k, v in x.items():
            if k != "path":
                yield from numbers(v, f"{at}/{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from numbers(v, f"{at}[{i}]")
    elif isinstance(x, (int, float)):
        yield at, float(x)


a, b = (dict(numbers(json.load(open(p))["runs"])) for p in sys.argv[1:3])
assert a.keys() == b.keys(), "different results: " + str(sorted(a.keys() ^ b.keys())[:5])
rel = {k: abs(a[k] - b[k]) / max(abs(a[k]), abs(b[k]), 1e-12) for k in a}
worst = max(rel, key=rel.get)
differ = sum(v > 0 for v in rel.values())
print(f"{sys.argv[1]} vs {sys.argv[2]}: " + ("identical" if not differ else
      f"{differ} of {len(rel)} numbers differ, at most by {rel[worst]:.1e} relative ({worst})"))
