"""The result model as the API's area modules and the tests import it: :mod:`fddcli.result`.

The model lives at the package root so that every layer defines its results beside its algorithm
(``fddcli.estimate.results``, ``fddcli.des.results``); this module is its name under ``fddcli.api``.
"""
from ..result import ABSENT, DIALECT, Result, finite, json_schema, meta, result, schema_errors, unit

__all__ = ["ABSENT", "DIALECT", "Result", "finite", "json_schema", "meta", "result", "schema_errors", "unit"]
