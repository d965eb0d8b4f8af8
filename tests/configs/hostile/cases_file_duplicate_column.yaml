# expect: cases_duplicate_column.csv:1: column u0_mps is given twice
cases_file: cases_duplicate_column.csv
