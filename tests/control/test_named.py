"""Named controllers: validation, equality, the PD and paper baselines."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.control import named
from rbctrl.control.paper import PAPER_K
from rbctrl.errors import InvalidInputError


def test_pd_is_critically_damped_at_omega_n():
    """PD with ζ = 1 has k_p = ω_n², k_d = 2ω_n and a double pole at −ω_n per joint."""
    c = named.pd(3, omega_n=2.0)
    assert c.name == "pd" and np.allclose(c.K, np.hstack([4 * np.eye(3), 4 * np.eye(3)]))
    assert np.allclose(c.poles(), -2.0, atol=1e-6)


def test_paper_gain_is_eq_39():
    """The paper's controller is Eq. (39), which stabilises the nominal loop (u = −K x)."""
    c = named.paper()
    assert c.name == "paper" and np.array_equal(c.K, PAPER_K)
    assert np.all(c.poles().real < 0)


def test_equality_and_hash_follow_name_and_gain():
    """Controllers are equal (and hash equal) exactly when name and K agree."""
    a, b = named.Controller("a", np.eye(2, 4)), named.Controller("a", np.eye(2, 4))
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    assert a != named.Controller("b", np.eye(2, 4))
    assert a != named.Controller("a", 2 * np.eye(2, 4))


def test_gain_is_copied_and_read_only():
    """K is a read-only copy: changing the input array later does not change the controller."""
    K = np.eye(1, 2)
    c = named.Controller("c", K)
    K[0, 0] = 5.0
    assert c.K[0, 0] == 1.0
    with pytest.raises(ValueError, match="read-only"):
        c.K[0, 0] = 2.0


@pytest.mark.parametrize(
    ("name", "K", "match"),
    [
        ("", np.eye(1, 2), "non-empty name"),
        ("x", np.eye(2), r"shape \(n, 2n\), got \(2, 2\)"),
        ("x", [[1.0, np.nan]], "non-finite"),
        ("x", [["a", "b"]], "not numeric"),
    ],
)
def test_bad_controllers_are_refused(name, K, match):
    """An empty name, a non-(n, 2n) K, NaN or text raise InvalidInputError naming the fault."""
    with pytest.raises(InvalidInputError, match=match):
        named.Controller(name, K)


def test_gains_keep_order_and_refuse_duplicates():
    """gains() maps names to K in list order and rejects a repeated name."""
    out = named.gains([named.pd(2), named.paper()])
    assert list(out) == ["pd", "paper"]
    with pytest.raises(InvalidInputError, match="two controllers"):
        named.gains([named.paper(), named.paper()])
