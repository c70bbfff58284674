"""Result files: atomic writes (a file appears whole or not at all), the CSV formatter and
the block writers of CSV and Parquet (pyarrow, an optional extra, imported when used)."""
