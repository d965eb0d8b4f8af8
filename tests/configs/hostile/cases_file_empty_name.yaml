# expect: cases_empty_name.csv:3: name = . Violated constraint: a non-empty name
cases_file: cases_empty_name.csv
