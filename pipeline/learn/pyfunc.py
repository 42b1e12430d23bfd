"""MLflow pyfunc wrapper: a feature table in, predicted corner and probabilities out."""

from __future__ import annotations

import pandas as pd

import mlflow.pyfunc

from pipeline.learn.evaluate import (  # noqa: F401  (re-exported)
    PRED_COLUMN, PROBA_PREFIX, model_features, output_classes, predict_frame,
)


class LocatorModel(mlflow.pyfunc.PythonModel):
    """pyfunc model around a fitted screenwatch classifier saved as the ``estimator``
    artifact (joblib).  ``predict`` returns :func:`predict_frame`'s table."""

    def __init__(self, estimator=None):
        self.estimator = estimator

    def load_context(self, context):
        """Load the estimator from the logged artifact."""
        import joblib

        self.estimator = joblib.load(context.artifacts["estimator"])

    def predict(self, context, model_input: pd.DataFrame, params=None) -> pd.DataFrame:
        """Predicted corner and probabilities for a feature DataFrame."""
        return predict_frame(self.estimator, model_input)
