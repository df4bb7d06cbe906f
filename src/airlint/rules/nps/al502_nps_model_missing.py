"""AL502 nps-model-missing: NPS_JSBSIM_MODEL names a model that is not in the tree."""

from __future__ import annotations

import os

from airlint.findings import Severity
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.nps.shared import MODEL_FOLDER, NPS_UNCHECKED, lookup_of


class NpsModelMissing(Rule):
    """``NPS_JSBSIM_MODEL`` names a JSBSim model that the Paparazzi tree does not have.

    What it does: NPS loads ``conf/simulator/jsbsim/aircraft/<model>.xml`` of the Paparazzi
    tree (``init_jsbsim`` in ``sw/simulator/nps/nps_fdm_jsbsim.cpp`` passes that folder and the
    model's name to JSBSim's ``LoadModel``). The rule looks for that file in the airframe's
    tree (``--paparazzi-home``, ``PAPARAZZI_HOME``, the configuration, or the nearest folder
    above the airframe that holds ``conf/airframes``) and reports the define when it is not
    there. It reports only in a whole Paparazzi tree (the root has ``conf/modules`` and
    ``sw``); elsewhere ``airlint check`` says once on standard error that the simulators were
    not checked. A model the airframe does not name (NPS then uses ``AIRFRAME_NAME``) is not
    looked for.

    Why it matters: the simulator exits at start ("JSBSim could not be started"), so the
    airframe cannot be tested in simulation.

    Failing example::

        <define name="JSBSIM_MODEL" value="no_such_model"/>

    Passing example::

        <define name="JSBSIM_MODEL" value="example_x_quad"/>

    Fix safety: no automatic fix: only the user knows which model flies this airframe.
    """

    code = "AL502"
    name = "nps-model-missing"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        lookup = context.shared(lookup_of)
        if lookup is None or lookup.found:
            return
        if lookup.path is None or not lookup.complete_tree:
            context.notes.add(NPS_UNCHECKED)
            return
        attribute = lookup.define.value_attr
        assert attribute is not None
        folder = os.path.join(*MODEL_FOLDER)
        context.report(
            cls,
            attribute.value_start,
            attribute.value_end,
            f"NPS_JSBSIM_MODEL is {lookup.name}, but the tree has no {folder}/{lookup.name}.xml: "
            "the simulator exits at start (JSBSim could not be started)",
        )
