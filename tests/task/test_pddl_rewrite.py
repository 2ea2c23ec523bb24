"""Rewriting what unified-planning's reader cannot parse: `either` types, derived predicates, name clashes."""

from __future__ import annotations

from pathlib import Path

import pytest

from oceanplan.errors import InputError
from oceanplan.task.pddl_io import read
from oceanplan.task.pddl_rewrite import rewrite
from oceanplan.task.sexp import parse

FEATURES = Path(__file__).parents[1] / "data" / "features"


def pair(name: str) -> tuple[Path, Path]:
    return FEATURES / f"{name}_domain.pddl", FEATURES / f"{name}_problem.pddl"


def test_an_either_parameter_splits_the_action_and_maps_back_to_its_name():
    done = read(*pair("either"))
    names = sorted(a.name for a in done.problem.actions)
    assert names == ["move_plane", "move_truck"] and done.rewritten == ("either types",)
    assert done.action_name("move_truck") == "move" and done.action_name("other") == "other"
    at = done.problem.fluent("at")
    assert at.signature[0].type.name == "vehicle"  # widened to the nearest type above truck and plane


def test_an_either_quantifier_splits_into_one_per_type():
    domain = (
        "(define (domain q) (:types a b) (:predicates (p ?x - (either a b)) (done))"
        " (:action go :parameters () :precondition (forall (?x - (either a b)) (p ?x)) :effect (done)))"
    )
    text = rewrite(domain, None, "d", "p")
    assert text is not None
    assert "(and (forall (?x - a) (p ?x)) (forall (?x - b) (p ?x)))" in text.domain


def test_a_type_named_like_an_object_is_renamed_apart():
    done = read(*pair("name_clash"))
    assert done.rewritten == ("type cart renamed apart",)
    assert done.problem.object("cart").type.name == "cart_type"


def test_derived_predicates_are_inlined_into_preconditions_and_goals():
    domain, problem = pair("derived")
    goal = problem.read_text().replace("(:goal (slept bedroom))", "(:goal (and (slept bedroom) (safe hall)))")
    text = rewrite(domain.read_text(), goal, str(domain), str(problem))
    assert text is not None and text.features == ("derived predicates inlined",)
    assert ":derived" not in text.domain and "(safe" not in text.domain + text.problem
    assert "(forall (?d_d" in text.problem  # the rule's bound variable, renamed apart


def test_a_recursive_derived_predicate_is_refused_in_one_line_naming_it():
    with pytest.raises(InputError) as refused:
        read(*pair("derived_recursive"))
    message = str(refused.value)
    assert "derived_recursive_domain.pddl" in message and "reach is recursive (reach -> reach)" in message
    assert "no engine here takes it" in message and "\n" not in message


def test_a_domain_that_only_mentions_either_in_a_comment_is_read_as_it_is(tmp_path):
    domain = tmp_path / "d.pddl"
    domain.write_text("; (either is not used here)\n" + (FEATURES / "equality_domain.pddl").read_text())
    assert read(domain, pair("equality")[1]).rewritten == ()


def test_an_unbalanced_parenthesis_names_its_line():
    with pytest.raises(InputError, match=r"d:2: unbalanced '\('"):
        parse("(define (domain x)\n (:action go", "d")


def test_a_variable_of_a_derived_body_only_is_quantified_existentially():
    domain = (
        "(define (domain f) (:requirements :derived-predicates) (:predicates (holds ?r ?x) (busy ?r) (done ?r))"
        " (:derived (busy ?r) (holds ?r ?x))"
        " (:action finish :parameters (?r) :precondition (busy ?r) :effect (done ?r)))"
    )
    text = rewrite(domain, None, "d", "p")
    assert text is not None and "(:requirements :strips)" in text.domain
    assert ":precondition (exists (?x_d1) (holds ?r ?x_d1))" in text.domain
