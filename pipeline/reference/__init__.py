"""The commissioning reference: each test read against the record of the same screen when its
isolators were new.

A screen's healthy isolators scatter a few per cent about their nominal stiffness, and that
scatter looks like a small fault to a model that sees one test alone.  It is a property of the
screen, not of the test, so a plant that records its screen at commissioning can cancel it.

- :mod:`~pipeline.reference.runs`: the simulated reference run of each scenario;
- :mod:`~pipeline.reference.pairing`: a test table with its reference's features beside it
  (``ref.<feature>``), for simulated scenarios, campaign configs and scored measurements;
- :mod:`~pipeline.reference.locator`: the fault locator that reads a test and its reference.
"""
