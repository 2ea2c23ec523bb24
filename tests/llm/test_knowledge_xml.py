"""The marine-knowledge XML: the shipped file, and hostile or malformed files rejected by name."""

from __future__ import annotations

from xml.sax.saxutils import escape

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.errors import InputError
from oceanplan.llm.knowledge import check_against, default_knowledge_path, load_knowledge, parse_knowledge

BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol9 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
]>
<marine_knowledge><other>&lol9;</other></marine_knowledge>
"""
EXTERNAL = """<?xml version="1.0"?>
<!DOCTYPE m [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<marine_knowledge><other>&secret;</other></marine_knowledge>
"""


def test_shipped_knowledge_matches_the_domain(knowledge, auv_problem):
    targets = tuple(o.name for o in auv_problem.all_objects if o.type.name == "target")
    check_against(knowledge, targets)
    assert set(knowledge.names()) == set(targets)
    reef = knowledge.target("coral_reef")
    assert "reef" in reef.synonyms and "sunlight" in reef.hints[0].text
    assert "shipwreck" in knowledge.target("warship").synonyms
    assert knowledge.landscapes and knowledge.others
    assert (
        knowledge.target("warship").sonar_pd
        > knowledge.target("coral_reef").sonar_pd
        > knowledge.target("glider").sonar_pd
    )  # a sonar sees a wreck far better than a slender glider


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (BILLION_LAUGHS, "declares a DTD"),
        (EXTERNAL, "declares a DTD"),
        ("<marine_knowledge><target name='warship'>", "not well-formed XML"),
        ("<knowledge/>", "root element is <knowledge>"),
        (
            "<marine_knowledge><target name='warship'><colour>grey</colour></target></marine_knowledge>",
            "unexpected <colour>",
        ),
        (
            "<marine_knowledge><target name='warship'><hint>no where</hint></target></marine_knowledge>",
            "needs a non-empty 'where' attribute",
        ),
        ("<marine_knowledge><other>fish</other></marine_knowledge>", "no <target> elements"),
        ("<marine_knowledge><target name='warship' sonar_pd='high'/></marine_knowledge>", "expected a probability"),
    ],
)
def test_bad_xml_is_rejected_naming_the_file(tmp_path, text, fragment):
    path = tmp_path / "knowledge.xml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_knowledge(path)
    assert fragment in str(err.value) and str(path) in str(err.value)


def test_missing_file_and_foreign_target(tmp_path):
    with pytest.raises(InputError, match="cannot read the knowledge file"):
        load_knowledge(tmp_path / "absent.xml")
    path = tmp_path / "k.xml"
    path.write_text("<marine_knowledge><target name='submarine'/></marine_knowledge>")
    with pytest.raises(InputError, match="'submarine' is not an object of the domain"):
        check_against(load_knowledge(path), ("warship", "glider", "coral_reef"))


FUZZ = settings(max_examples=150, deadline=5000, suppress_health_check=[HealthCheck.too_slow])
SHIPPED = default_knowledge_path().read_text(encoding="utf-8")
TAGS = st.sampled_from(["marine_knowledge", "target", "description", "synonym", "hint", "landscape", "other", "x"])
ATTRS = st.dictionaries(
    st.sampled_from(["name", "label", "sonar_pd", "where", "kind"]),
    st.sampled_from(["warship", "glider", "0.5", "nan", "inf", "1e999", "-1", "", " ", "&amp;", "plain"])
    | st.text(alphabet=st.characters(blacklist_categories=("Cs", "Cc")), max_size=6),
    max_size=3,
)
TEXT = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12)


def _element(children):
    return st.builds(
        lambda tag, attrs, text, kids: (
            f"<{tag}"
            + "".join(f' {k}="{escape(v, {chr(34): "&quot;"})}"' for k, v in attrs.items())
            + f">{escape(text)}{''.join(kids)}</{tag}>"
        ),
        TAGS,
        ATTRS,
        TEXT,
        st.lists(children, max_size=4),
    )


TREES = st.recursive(TEXT.map(escape), _element, max_leaves=12)
DOCUMENTS = TREES.map(lambda t: f"<marine_knowledge>{t}</marine_knowledge>") | _element(TREES)


def _parsed_or_named(data: str | bytes) -> None:
    try:
        knowledge = parse_knowledge(data, "fuzz.xml")
    except InputError as exc:
        assert str(exc).startswith("fuzz.xml")
        return
    assert knowledge.targets and len(set(knowledge.names())) == len(knowledge.names())
    assert all(t.sonar_pd is None or 0.0 < t.sonar_pd < 1.0 for t in knowledge.targets)


@FUZZ
@given(data=st.text(max_size=400) | st.binary(max_size=400) | DOCUMENTS)
def test_any_document_is_knowledge_or_an_input_error_naming_the_file(data):
    _parsed_or_named(data)


@FUZZ
@given(at=st.integers(0, len(SHIPPED)), cut=st.integers(0, 40), junk=st.text(alphabet='<>/="&;! ax\n', max_size=12))
def test_the_shipped_file_damaged_anywhere_is_knowledge_or_an_input_error(at, cut, junk):
    _parsed_or_named(SHIPPED[:at] + junk + SHIPPED[at + cut :])


def test_deep_nesting_and_a_binary_file_are_input_errors(tmp_path):
    _parsed_or_named("<marine_knowledge>" + "<other>" * 100_000 + "</other>" * 100_000 + "</marine_knowledge>")
    path = tmp_path / "k.xml"
    path.write_bytes(bytes(range(256)) * 10)
    with pytest.raises(InputError, match="not well-formed XML"):
        load_knowledge(path)
    with pytest.raises(InputError, match="cannot read the knowledge file"):
        load_knowledge(tmp_path)
