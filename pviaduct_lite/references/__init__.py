"""Independent references the book checks the periodic (Floquet) method against.

Closed forms, time integration and brute-force models, none of which uses the
Floquet transform of the periodic viaduct.  Nothing is re-exported here; import
the modules by name, e.g. ``from pviaduct_lite.references import moving_force``.

Modules
-------
:mod:`.moving_force`
    Closed-form moving constant force on a simply supported span (Frýba ch. 1).
:mod:`.modal_vehicles`
    Moving mass and moving sprung mass on one span, by time integration of the
    modal model.
:mod:`.modal_beam`
    The modal model of the span that the vehicle integrators share.
:mod:`.span_chains`
    The same vehicles on a row of decoupled spans, the vehicle state carried
    span to span, and the periodic fixed point.
:mod:`.brute_force`
    Many-span models assembled without the Floquet transform.
:mod:`.limits`
    Parameter sets for the limit cases, such as decoupled simply supported spans.
:mod:`.validation`
    Argument checks shared by the modules above.
"""
