# Console: warnings only (stages print their own progress); the file gets everything,
# including the traceback behind a one-line CLI error.
version: 1
formatters:
  simple:
    format: "[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"
handlers:
  console:
    class: logging.StreamHandler
    formatter: simple
    level: WARNING
    stream: ext://sys.stderr
  file:
    class: logging.FileHandler
    formatter: simple
    level: DEBUG
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
root:
  level: INFO
  handlers: [console, file]
disable_existing_loggers: false
