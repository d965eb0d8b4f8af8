# expect: cases_file
cases_file: /nonexistent/perch_cases.csv
