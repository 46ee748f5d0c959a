"""The base of every model of the SDK, generated or not."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class SpinaxisModel(BaseModel):
    """Response models keep fields they do not know (``model.model_extra``), never refuse them, so an
    older client keeps working against a newer service. Request models that the contract closes
    (``additionalProperties: false``, e.g. Scenario) set ``extra="forbid"`` themselves."""

    model_config = ConfigDict(extra="allow", populate_by_name=True, protected_namespaces=())

    def _assign(self, other: SpinaxisModel) -> None:
        """Take every value of ``other`` (a fresher copy of the same run or sweep), in place."""
        self.__dict__.update(other.__dict__)
        object.__setattr__(self, "__pydantic_extra__", dict(other.__pydantic_extra__ or {}))
        object.__setattr__(self, "__pydantic_fields_set__", set(other.__pydantic_fields_set__))
