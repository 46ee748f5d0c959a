"""The base of every model of the SDK, generated or not, and how a request model goes on the wire."""

from __future__ import annotations

from functools import cache
from typing import Any, Literal, get_args, get_origin

from pydantic import BaseModel, ConfigDict, ValidationInfo, ValidatorFunctionWrapHandler, model_validator

# Validation context of a response body (see SpinaxisModel._open_in_responses).
RESPONSE_CONTEXT = {"response": True}


@cache
def _tag_fields(model: type[BaseModel]) -> frozenset[str]:
    """Fields whose type is one constant (``command: Literal["mode"]``): the tags of tagged unions."""
    return frozenset(
        name
        for name, info in model.model_fields.items()
        if get_origin(info.annotation) is Literal and len(get_args(info.annotation)) == 1
    )


class SpinaxisModel(BaseModel):
    """Response models keep fields they do not know (``model.model_extra``), never refuse them, so an
    older client keeps working against a newer service. Request models that the contract closes
    (``additionalProperties: false``, e.g. Scenario) set ``extra="forbid"`` themselves. Assigning a
    field validates the value at once."""

    model_config = ConfigDict(extra="allow", populate_by_name=True, protected_namespaces=(), validate_assignment=True)

    @model_validator(mode="wrap")
    @classmethod
    def _open_in_responses(cls, data: Any, handler: ValidatorFunctionWrapHandler, info: ValidationInfo) -> Any:
        # A closed model (Scenario) inside a response drops members it does not know instead of refusing
        # the whole document: a newer service may add a scenario field. Requests stay closed.
        if (
            cls.model_config.get("extra") == "forbid"
            and isinstance(data, dict)
            and (info.context or {}).get("response")
        ):
            known = set(cls.model_fields) | {f.alias for f in cls.model_fields.values() if f.alias}
            data = {key: value for key, value in data.items() if key in known}
        return handler(data)

    def model_post_init(self, context: Any, /) -> None:
        # A tag is sent even when left at its default: the service needs it to pick the union member.
        tags = _tag_fields(type(self))
        if tags:
            self.__pydantic_fields_set__.update(tags)

    def _assign(self, other: SpinaxisModel) -> None:
        """Take every value of ``other`` (a fresher copy of the same run or sweep), in place."""
        self.__dict__.update(other.__dict__)
        object.__setattr__(self, "__pydantic_extra__", dict(other.__pydantic_extra__ or {}))
        object.__setattr__(self, "__pydantic_fields_set__", set(other.__pydantic_fields_set__))


def request_json(model: BaseModel) -> Any:
    """``model`` as a request body: the fields that were given (the service fills in its defaults, so an
    absent field is not sent as null), after validating the whole model again, changes included.

    Raises ``pydantic.ValidationError`` (every invalid field, before anything is sent).
    """
    data = model.model_dump(mode="json", by_alias=True, exclude_unset=True)
    type(model).model_validate(data)
    return data
