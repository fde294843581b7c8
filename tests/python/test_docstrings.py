"""Every public name of the Python API has a numpydoc docstring: a docstring (GL08), every
parameter documented (PR01) and no unknown one (PR02), and a Returns section (RT01).

Walks ``sweptwing.__all__`` (functions and classes, and the public methods and properties of
the classes) and the ``__all__`` of ``sweptwing.plot`` and ``sweptwing.distributed``."""

import inspect

import pytest

import sweptwing as sw

validate = pytest.importorskip("numpydoc.validate")

CHECKED = {"GL08", "PR01", "PR02", "RT01"}


def public_names():
    names = []
    for module, prefix in ((sw, "sweptwing"), (sw.plot, "sweptwing.plot"), (sw.distributed, "sweptwing.distributed")):
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.ismodule(obj) or not (callable(obj) or inspect.isclass(obj)):
                continue  # submodules are walked themselves; constants have no sections
            names.append(f"{prefix}.{name}")
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    names.append(f"{prefix}.{name}.{attr}")
    return names


NAMES = public_names()


def test_the_walk_finds_the_api():
    assert "sweptwing.lco" in NAMES and "sweptwing.LcoTable.to_pandas" in NAMES
    assert "sweptwing.plot.vg" in NAMES and "sweptwing.distributed.sweep" in NAMES
    assert len(NAMES) > 200


@pytest.mark.parametrize("name", NAMES)
def test_numpydoc_sections(name):
    result = validate.validate(name)
    errors = [f"{code}: {message}" for code, message in result["errors"] if code in CHECKED]
    assert not errors, f"{name}:\n" + "\n".join(errors)


def test_compiled_functions_have_text_signatures():
    """numpydoc reads the parameters of a compiled function from its ``__text_signature__``."""
    compiled = [getattr(sw, n) for n in sw.__all__ if inspect.isbuiltin(getattr(sw, n))]
    assert len(compiled) >= 10
    for f in compiled:
        assert f.__text_signature__, f.__name__
        assert list(inspect.signature(f).parameters)[0] == "case", f.__name__


def test_compiled_functions_and_methods_have_a_returns_section():
    """RT01 for what numpydoc cannot see: it looks for a ``return`` in the source, and a compiled
    function has none, so every public compiled function and method must state its Returns
    section itself (properties return their value and are described instead)."""
    compiled = []
    for name in sw.__all__:
        obj = getattr(sw, name)
        if inspect.isbuiltin(obj):
            compiled.append((name, obj))
        elif inspect.isclass(obj) and obj.__module__ == "sweptwing._core":
            for attr, member in vars(obj).items():
                if attr.startswith("_") or isinstance(member, property) or inspect.isgetsetdescriptor(member):
                    continue
                function = getattr(obj, attr)  # the function itself, for a static method
                if inspect.isbuiltin(function) or inspect.ismethoddescriptor(function):
                    compiled.append((f"{name}.{attr}", function))
    assert len(compiled) >= 20
    missing = [n for n, f in compiled if "Returns\n" not in inspect.cleandoc(f.__doc__ or "")]
    assert not missing, f"no Returns section: {missing}"
