"""The marine-knowledge XML: the shipped file, and hostile or malformed files rejected by name."""

from __future__ import annotations

import pytest

from oceanplan.errors import InputError
from oceanplan.llm.knowledge import check_against, load_knowledge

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
