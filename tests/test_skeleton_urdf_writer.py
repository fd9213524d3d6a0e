"""The URDF writer's attribute quoting: what an XML parser reads back is the name written."""

import xml.etree.ElementTree as ET

import pytest

from predyn.skeleton.urdf_writer import quoteattr


@pytest.mark.parametrize("name", ["pelvis", "a&b", "<link>", 'say "hi"', "it's", "tab\there",
                                  "two\nlines"])
def test_quoteattr_round_trips_through_an_xml_parser(name):
    element = ET.fromstring(f"<link name={quoteattr(name)}/>")
    assert element.get("name") == name


def test_plain_names_are_only_wrapped_in_quotes():
    assert quoteattr("hip_flexion_r") == '"hip_flexion_r"'
