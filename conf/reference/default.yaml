# The commissioning reference (pipeline.reference): each test read against the record of the same
# screen taken when its isolators were new.  The large-holdout study found the 2 % healthy corner
# scatter hides the small faults most; it is a property of each screen, so its own record cancels it.
seed: 20261218                     # the reference runs' own draws (speed, motor phase, noise level, seed)
commissioning_c: {min: 10.0, max: 25.0}   # isolator and motor temperature at commissioning, degC
datasets: [training, holdout]      # simulated datasets whose scenarios get one reference run each
# Mount drift between commissioning and a test (settling, compression set, ageing), per corner:
# each scenario's sigma ~ U(min, max), each corner's drift ~ N(0, sigma), a fraction of its
# stiffness.  A locator trained on exact records lost its gain from 2 % of drift (the
# reference-ageing study); the hold-out's range goes past training's, as its other nuisances do.
drift:
  training: {min: 0.0, max: 0.03}
  holdout: {min: 0.0, max: 0.04}
campaign:
  # The campaign's commissioning record of each isolator kind: its lowest-numbered healthy config,
  # cold tests (the ambient condition), feature-wise median per sensor family.  Fixed by that rule,
  # not by any score: those configs then read their own record, so configs 1, 3, 4, 6, 7 and 9 are
  # the test.
  configs: {resatec: 2, coil: 5, rubber: 8}
  condition: cold
