"""Strict XML well-formedness, judged by expat (a C parser), with no DTD or entity loading."""

from __future__ import annotations

from xml.parsers import expat


def first_error(data: bytes) -> tuple[int, str] | None:
    """The byte offset and message of the first well-formedness error, or None if well-formed.

    External entities and parameter entities are never loaded; a DTD that declares entities is
    itself reported, so nothing is expanded.
    """
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)

    def refuse_entity(*_: object) -> None:
        raise _EntityDeclared

    parser.EntityDeclHandler = refuse_entity
    try:
        parser.Parse(data, True)
    except _EntityDeclared:
        return parser.CurrentByteIndex, "entity declarations are not allowed in an airframe"
    except expat.ExpatError as error:
        message = expat.ErrorString(error.code) or str(error)
        return max(parser.ErrorByteIndex, 0), message
    except (LookupError, ValueError) as error:  # a declared encoding Python cannot give expat
        return 0, f"the declared encoding cannot be used: {error}"
    return None


class _EntityDeclared(Exception):
    pass
