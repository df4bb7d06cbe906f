"""File rules (AL0xx): can the file be read, by strict XML tools and by Paparazzi's parser?

:mod:`airlint.rules.file.gate` runs them first and decides whether the other families run.
"""

MODULES = (
    "al001_xml_not_well_formed",
    "al002_unreadable_airframe",
    "al003_include_not_found",
    "al004_include_escapes_root",
    "al005_include_uses_ac_id",
    "al006_dtd_rejects",
    "al007_doctype_not_found",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""
