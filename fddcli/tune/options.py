"""``fdd rules tune``'s options: :class:`TuneOptions`, checked once, where they are made."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..errors import Named, OptionError

METHODS = ("lse", "anfis", "de", "anneal", "powell")
#: epochs (generations, iterations, sweeps) when none are given
DEFAULT_EPOCHS = {"lse": 1, "anfis": 10, "de": 30, "anneal": 100, "powell": 20}
#: the command-line options whose names differ from the fields of :class:`TuneOptions`
FLAGS = {"parts": "--tune", "targets": "--target"}


def named(text: str, *names: str) -> Named:
    """An error message naming fields of :class:`TuneOptions` (their options on the command line)."""
    return Named(text, *names, flags=FLAGS)


@dataclass(frozen=True, kw_only=True)
class TuneOptions:
    """How :func:`fddcli.api.tune.tune` tunes a rule base (``fdd rules tune``): the ``targets`` (one
    column per output) and ``inputs`` columns (default: named as the inputs; with ``init``, every
    other column but ``time``), the ``method`` and the ``parts`` tuned (:mod:`fddcli.tune.params`),
    ``epochs`` (:data:`DEFAULT_EPOCHS`), ``validation`` rows (the epoch with the least validation
    error is returned) or ``kfold`` cross-validation of the epoch count (folds of consecutive rows),
    the ``seed``, ``init`` (``grid:N[,SHAPE]`` or ``clusters:K``: a rule base made from the data) and
    the rule set ``system``. A bad value raises OptionError naming the field.
    """

    targets: tuple[str, ...] = ()
    inputs: tuple[str, ...] | None = None
    method: Literal["lse", "anfis", "de", "anneal", "powell"] = "anfis"
    parts: tuple[str, ...] = ("mf", "consequents")
    epochs: int | None = None
    validation: object = None
    kfold: int | None = None
    seed: int = 0
    init: str | None = None
    system: str | None = None

    def __post_init__(self):
        from .params import PARTS

        object.__setattr__(self, "targets", tuple(self.targets))
        object.__setattr__(self, "inputs", tuple(self.inputs) if self.inputs else None)
        object.__setattr__(self, "parts", tuple(self.parts))
        if self.init is not None and len(self.targets) != 1:
            raise OptionError(named(f"{{init}} makes a rule base with one output, but {len(self.targets)} targets "
                                    "were given; give one {targets}", "init", "targets"), "targets", FLAGS["targets"])
        if self.method not in METHODS:
            raise OptionError(f"expected one of {', '.join(METHODS)}, but found '{self.method}'", "method")
        if not self.parts or any(p not in PARTS for p in self.parts):
            raise OptionError(f"expected a comma-separated subset of {', '.join(PARTS)}, but found "
                              f"'{','.join(self.parts)}'", "parts", FLAGS["parts"])
        if self.kfold is not None and self.validation is not None:
            raise OptionError(named("give {validation} FILE or {kfold} K, not both", "validation", "kfold"), "kfold")
        if self.kfold is not None and self.kfold < 2:
            raise OptionError(named(f"{{kfold}} needs at least 2 folds, but found {self.kfold}", "kfold"), "kfold")
        if self.epochs is not None and self.epochs < 1:
            raise OptionError(named(f"{{epochs}} must be at least 1, but found {self.epochs}", "epochs"), "epochs")

    @property
    def n_epochs(self) -> int:
        """The epochs to run: ``epochs``, else the method's default."""
        return self.epochs if self.epochs is not None else DEFAULT_EPOCHS[self.method]
