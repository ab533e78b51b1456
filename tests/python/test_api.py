# The type stub (t3tune.pyi) against the compiled module, and help() of every function: what an editor
# completes is what the module accepts.
import ast
import pydoc
import re

import t3tune

from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "apps" / "python" / "t3tune.pyi"


def stub_functions():
    """{name: [parameter names]} of the stub's module-level functions and Model's methods (Model.x)."""
    tree = ast.parse(STUB.read_text())
    found = {}

    def names(f):
        a = f.args
        return [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs if p.arg != "self"]

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            found[node.name] = names(node)
        elif isinstance(node, ast.ClassDef) and node.name == "Model":
            for f in node.body:
                if isinstance(f, ast.FunctionDef):
                    is_property = any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list)
                    found["Model." + f.name] = None if is_property else names(f)
    return found


def signature_names(obj):
    """Parameter names of pybind11's signature line, the first line of the docstring: name(a: T, b: T = v)."""
    line = obj.__doc__.splitlines()[0]
    inner = line[line.index("(") + 1:line.rindex(")")]
    depth, parts, current = 0, [], ""
    for ch in inner:  # split at top-level commas (defaults may hold lists)
        depth += ch in "([{" 
        depth -= ch in ")]}"
        if ch == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    parts.append(current)
    names = [re.match(r"\s*(\w+)", p).group(1) for p in parts if p.strip() and p.strip() not in ("*", "/")]
    return [n for n in names if n != "self"]


def test_the_stub_names_every_function_and_argument_of_the_module():
    stub = stub_functions()
    module_functions = [n for n in dir(t3tune) if not n.startswith("__") and callable(getattr(t3tune, n))
                        and n not in ("Model", "InputError")]
    assert sorted(n for n in stub if "." not in n) == sorted(module_functions)
    for name, params in stub.items():
        owner, attr = ("Model", name[6:]) if name.startswith("Model.") else (None, name)
        obj = getattr(t3tune.Model if owner else t3tune, attr)
        if params is None:
            assert isinstance(obj, property), name
            continue
        assert signature_names(obj) == params, name


def test_help_says_what_each_function_takes_and_returns():
    text = pydoc.render_doc(t3tune.simulate, renderer=pydoc.plaintext)
    assert "simulate(config: object = None, *, preset: object = None" in text
    for words in ["out_dir:", "trajectory.csv", "Returns", "KeyboardInterrupt"]:
        assert words in text, words
    for f in [t3tune.identify, t3tune.tune, t3tune.export, t3tune.evaluate, t3tune.load_model,
              t3tune.Model.evaluate, t3tune.Model.load]:
        doc = f.__doc__
        assert len(doc.splitlines()) >= 3 and f.__name__ + "(" in doc.splitlines()[0], f.__name__
