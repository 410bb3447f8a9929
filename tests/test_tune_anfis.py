"""Least squares and ANFIS on the MathWorks Mackey–Glass example (series generated in tests/mackey_glass.py)."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from fddcli.api.tune import tune
from fddcli.compile.membership import evaluate
from fddcli.tune.anfis import StepSize, rmse
from fddcli.tune.firing import Structure, sugeno_outputs
from fddcli.tune.search import engine_outputs
from mackey_glass import COLUMNS, pairs

TRAIN, CHECK = pairs()


@pytest.fixture(scope="module")
def lse_only():
    return tune(None, (COLUMNS, TRAIN), ["y"], init="grid:2", method="lse", parts=["consequents"],
                validation=(COLUMNS, CHECK))


@pytest.fixture(scope="module")
def anfis10():
    return tune(None, (COLUMNS, TRAIN), ["y"], init="grid:2", method="anfis", epochs=10,
                validation=(COLUMNS, CHECK))


def test_the_grid_is_the_examples_16_rules_of_two_gbell_mfs(lse_only):
    system = lse_only.tuned_system
    assert len(lse_only.resolved) == 16
    for i, var in enumerate(system.inputs):
        lo, hi = TRAIN[:, i].min(), TRAIN[:, i].max()
        assert [t.mf for t in var.terms] == ["gbellmf", "gbellmf"]
        # genfis1: a = (hi - lo) / (2N - 2), b = 2, centres at the data's ends
        assert [t.params for t in var.terms] == [[(hi - lo) / 2, 2.0, lo], [(hi - lo) / 2, 2.0, hi]]


def test_lse_equals_numpy_lstsq_on_the_normalised_firing_design_matrix(lse_only):
    X, y = TRAIN[:, :4], TRAIN[:, 4]
    system = lse_only.tuned_system
    # the design matrix from the engine's memberships, built here rule by rule (prod AND, rules in grid order)
    mu = [[evaluate(t.mf, t.params, X[:, i]) for t in var.terms] for i, var in enumerate(system.inputs)]
    w = np.stack([np.prod([mu[i][j] for i, j in enumerate(combo)], axis=0)
                  for combo in itertools.product(range(2), repeat=4)], axis=1)
    wbar = w / w.sum(axis=1, keepdims=True)
    A = np.concatenate([wbar[:, [r]] * np.column_stack([X, np.ones(len(X))]) for r in range(16)], axis=1)
    expected = np.linalg.lstsq(A, y, rcond=None)[0]
    got = np.concatenate([t.params for t in system.outputs[0].terms])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    # and the compiled engine evaluates the tuned rule base to A @ theta
    np.testing.assert_allclose(engine_outputs(system, lse_only.resolved, X)[:, 0], A @ expected, rtol=1e-12)


def test_lse_alone_reaches_the_examples_check_error(lse_only):
    # MathWorks' example: about 0.0036 before any premise tuning; fdd gets 0.003616 on the check set
    assert lse_only.validation_error == pytest.approx(0.0036, rel=0.02)
    assert lse_only.training_error == pytest.approx(0.00281, rel=0.02)
    assert lse_only.initial_error > 0.5  # consequents start at 0


def test_ten_anfis_epochs_lower_training_and_check_error_below_least_squares(anfis10, lse_only):
    first = anfis10.epochs[0]
    # epoch 1 is the least-squares step alone on the untouched premises
    assert (first.training, first.validation) == pytest.approx((lse_only.training_error, lse_only.validation_error),
                                                               rel=1e-9)
    assert len(anfis10.epochs) == 10
    assert anfis10.training_error < 0.85 * lse_only.training_error
    assert anfis10.validation_error < 0.95 * lse_only.validation_error
    assert any(m.parameter.startswith("input x1 term mf1:") for m in anfis10.moved)


def test_with_a_check_set_the_result_is_the_least_check_error_epoch():
    from fddcli.compile.check import check_fuzzy
    from fddcli.source import SourceMap
    from fddcli.spec.document import load_tree
    from fddcli.tune import anfis
    from fddcli.tune.init import initial_system

    X, Y = TRAIN[:, :4], TRAIN[:, 4:]
    tree = initial_system("grid:2", X, Y[:, 0], COLUMNS[:4], "y")
    checked = check_fuzzy(load_tree(tree, SourceMap("<t>"), ("fuzzy",)))["tuned"]
    # a step size of 0.2 overshoots: the check error rises after the first epochs
    best, history, chosen, _, _ = anfis.train(checked.system, checked.rules, X, Y, anfis.Hybrid(8, step=0.2),
                                              check=(CHECK[:, :4], CHECK[:, 4:]))
    checks = [e.validation for e in history]
    assert chosen == int(np.argmin(checks)) + 1 and chosen < 8
    assert min(checks) < checks[-1]
    structure = Structure.of(best, checked.rules)
    assert rmse(CHECK[:, 4:], sugeno_outputs(best, structure, CHECK[:, :4])) == pytest.approx(min(checks), rel=1e-12)


#: a MATLAB anfis run's printed training errors, epochs 1-35 (pastebin.com/ktpVJYDK), and the step sizes it
#: announced: "Step size increases to 0.011000 after epoch 5." ... "Step size decreases to 0.014495 after epoch 27."
MATLAB_ERRORS = [0.526408, 0.521497, 0.51674, 0.512241, 0.508087, 0.504324, 0.500598, 0.497137, 0.493688, 0.490005,
                 0.485432, 0.480021, 0.473408, 0.465153, 0.453594, 0.43889, 0.421046, 0.40159, 0.382221, 0.365148,
                 0.350241, 0.338119, 0.33224, 0.33563, 0.328952, 0.331637, 0.326748, 0.329037, 0.322979, 0.326925,
                 0.321856, 0.325369, 0.319302, 0.323909, 0.318592]
MATLAB_CHANGES = {5: 0.011, 9: 0.0121, 13: 0.01331, 17: 0.014641, 21: 0.016105, 27: 0.014495, 31: 0.013045}


def test_the_step_size_rule_changes_where_matlab_did():
    rule = StepSize(0.01)
    changes, last = {}, 0.01
    for epoch, err in enumerate(MATLAB_ERRORS[:34], start=1):
        step = rule.update(err)
        if step != last:
            changes[epoch] = round(step, 6)
        last = step
    assert changes == MATLAB_CHANGES


def test_the_forward_model_is_the_compiled_engine(anfis10):
    system, rules = anfis10.tuned_system, anfis10.resolved
    structure = Structure.of(system, rules)
    np.testing.assert_allclose(sugeno_outputs(system, structure, CHECK[:, :4]),
                               engine_outputs(system, rules, CHECK[:, :4]), rtol=1e-12)
