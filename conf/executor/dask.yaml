# Dask distributed: `executor=dask executor.address=tcp://scheduler:8786`.
# With address null a LocalCluster of n_workers processes is started for the job.
kind: dask
address: null
n_workers: 2
