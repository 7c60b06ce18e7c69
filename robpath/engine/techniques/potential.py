"""The two plain potential-field techniques: classic (Khatib) and modified (the paper's ρⁿ repulsion)."""

from robpath.engine.techniques import register
from robpath.engine.techniques.base import Technique


@register
class Classic(Technique):
    name = "classic"
    summary = "Khatib's repulsion ½α(1/ρ − 1/ρ0)²; robots stop at any local minimum"
    repulsion = "classic"


@register
class Modified(Technique):
    name = "modified"
    summary = "the paper's repulsion ½α(1/ρ − 1/ρ0)²(ρ_g/L_g)ⁿ: the target is the global minimum; no escape"
    repulsion = "modified"
