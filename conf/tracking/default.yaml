# MLflow: an embedded sqlite store at the repo root unless MLFLOW_TRACKING_URI says otherwise.
uri: ${oc.env:MLFLOW_TRACKING_URI,sqlite:///${paths.root}/mlflow.db}
artifacts: ${paths.root}/mlartifacts
registered_model: isolator-locator
