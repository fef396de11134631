"""Pydantic schemas at the edge of the API: types only; ranges are checked by the engines.

========================  ===============================================================
module                    what it holds
========================  ===============================================================
``description``           the cranktrain description JSON (mirrors engines/description.py)
``jobs``                  ``JobCreate``, ``JobCreated``, ``JobPublic``, ``JobsPublic``
``errors``                ``ErrorPublic``, the one error shape
``info``                  health, presets, models, validation answers
========================  ===============================================================
"""
