# The commissioning reference (pipeline.reference): each test read against the record of the same
# screen taken when its isolators were new.  The large-holdout study found the 2 % healthy corner
# scatter hides the small faults most; it is a property of each screen, so its own record cancels it.
seed: 20261218                     # the reference runs' own draws (speed, motor phase, noise level, seed)
commissioning_c: {min: 10.0, max: 25.0}   # isolator and motor temperature at commissioning, degC
datasets: [training, holdout]      # simulated datasets whose scenarios get one reference run each
# Mount drift between commissioning and a test (settling, compression set, ageing), per corner:
# each scenario's sigma ~ U(min, max), each corner's drift ~ N(0, sigma), a fraction of its
# stiffness.  Exact records (0, 0) by default: the reference-ageing study found the locator
# trained on them loses its gain from 2 % of drift, and one trained on drifting records
# (training U(0, 3 %), hold-out U(0, 4 %)) had no gain left at any drift and still lost at 4 %,
# so hgb_ref is for a fresh record and its hold-out figure is that best case (README).
drift:
  training: {min: 0.0, max: 0.0}
  holdout: {min: 0.0, max: 0.0}
campaign:
  # The campaign's commissioning record of each isolator kind: its lowest-numbered healthy config,
  # cold tests (the ambient condition), feature-wise median per sensor family.  Fixed by that rule,
  # not by any score: those configs then read their own record, so configs 1, 3, 4, 6, 7 and 9 are
  # the test.
  configs: {resatec: 2, coil: 5, rubber: 8}
  condition: cold
