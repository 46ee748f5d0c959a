"""The paper's analysis in closed form: orbit and Sun geometry, the gravity-gradient torque forms of the
Appendix and the secular (orbit-averaged) torque. Plain numpy, beside the compiled core."""
