"""cranksim's numerical core: numpy/scipy only, SI units inside, every array 0-based.

Engines take frozen dataclasses (:class:`engines.description.Cranktrain`) and return
:class:`engines.results.ModelResult`; a failure to converge is a result with a message, invalid
input a :class:`engines.errors.SpecError` naming the field.

=======================  ===========================================================================
module                   job
=======================  ===========================================================================
``constants``            legal values of every string flag (single source, reused by the API)
``errors``               ``SpecError(field, message)``
``checks``               range checks that raise SpecError
``description``          the cranktrain description and its JSON form
``presets``              the thesis' case studies as factories; firing-order helper
``kinematics``           slider-crank travel and its derivatives (pin offset included)
``combustion``           single-zone cylinder model that generates the shipped gas-pressure curve
``gas``                  gas-pressure tables: Fourier fit, interpolation over speed, gas force and moment
``crank_forces``         per-cylinder forces for a given speed history; free moments; order amplitudes
``signals``              summary numbers of periodic signals
``kinetostatic``         model 1: constant crank speed
``rigid_shaft``          numerics of the energy method (spectral integrals, critical speed)
``analytic``             model 2: rigid shaft with fluctuating speed, initial and critical speed
``flywheel_sizing``      flywheel inertia for a target cyclic irregularity
``torsion``              model 3: equivalent torsional chain, eigen-analysis
``torsion_response``     model 3: forced response at one speed (DFT of the crank moments)
``torsion_sweep``        model 3: response over speed, critical speeds, Campbell data
``mbs``                  model 4: general planar multibody engine (package)
``cranktrain_mbs``       model 4: the cranktrain built from mbs elements; steady state and run-up
``compare``              the models side by side with the thesis' Table-14 metric
``sweep``                parameter sweeps of any model over a grid of description variants
``sweep_executors``      where a sweep's points run: process pool, Dask cluster, or in process
``studies``              the thesis' case studies (Table 14, flywheel, torsion, numerical damping)
``models``               the table of models and ``run_model``
``results``              ``ModelResult``
``options``              parsing of model options
=======================  ===========================================================================
"""
