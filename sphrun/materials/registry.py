"""The material registry: LS-DYNA material number -> material model (:class:`.base.MaterialModel`).

Adding a material is one module (its model object: translation, validation, pack, state, update,
wave speed), one line in :data:`MODULES`, and its keyword table in ``sphrun/deck/keywords/material.py``
(docs/architecture.md, "How to add a material").
"""

from __future__ import annotations

from importlib import import_module

from .base import MaterialModel

#: the material modules, one line each (each defines ``MODEL``), in the order the builder reads the keywords
MODULES = (
    "elastic",  # MAT_001
    "plastic_kinematic",  # MAT_003
    "null",  # MAT_009
    "johnson_cook",  # MAT_015
)

#: kind -> model
REGISTRY: dict[int, MaterialModel] = {}
for _name in MODULES:
    _model = import_module(f"{__package__}.{_name}").MODEL
    if _model.kind in REGISTRY:
        raise ImportError(f"sphrun.materials.{_name}: material number {_model.kind} is registered twice")
    REGISTRY[_model.kind] = _model
del _name, _model


def get(kind: int) -> MaterialModel:
    """The model of material number ``kind``; ValueError for a kind sphrun does not implement."""
    try:
        return REGISTRY[int(kind)]
    except KeyError:
        raise ValueError(f"sphrun.materials: material kind {kind} is not implemented (implemented: "
                         f"{', '.join(m.keyword for m in REGISTRY.values())})") from None


def models() -> tuple[MaterialModel, ...]:
    """Every registered model, in registry order."""
    return tuple(REGISTRY.values())


def kinds() -> frozenset[int]:
    return frozenset(REGISTRY)
