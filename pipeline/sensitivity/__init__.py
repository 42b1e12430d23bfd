"""Feature sensitivity study (thesis Section 4.3): metrics, Figure 80 bins, rankings, reports.

Science in :mod:`~pipeline.sensitivity.metrics`, :mod:`~pipeline.sensitivity.bins` and
:mod:`~pipeline.sensitivity.study`; files in :mod:`~pipeline.sensitivity.report`.
"""

from pipeline.sensitivity.bins import BIN_IDS, BINS, FeatureName, feature_bin, feature_columns, parse_feature, try_parse
from pipeline.sensitivity.metrics import (avg_abs_pct_diff, normalised_xcorr, percent_difference, sensitivity_ratio,
                                          sign_agreement)
from pipeline.sensitivity.study import (DEFAULT_COMPARISONS, SensitivityResults, StudyResult, campaign_study,
                                        cold_vs_hot, model_ranking, rank_bins, ranking, run_study, selection_table,
                                        simulation_study)

__all__ = [
    "BINS", "BIN_IDS", "FeatureName", "parse_feature", "try_parse", "feature_bin", "feature_columns",
    "avg_abs_pct_diff", "normalised_xcorr", "percent_difference", "sensitivity_ratio", "sign_agreement",
    "DEFAULT_COMPARISONS", "SensitivityResults", "StudyResult", "simulation_study", "campaign_study", "cold_vs_hot",
    "ranking", "rank_bins", "model_ranking", "selection_table", "run_study",
]
