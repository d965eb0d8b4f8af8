# expect: case heavy in cases_cannot_hover.csv: its plant cannot hover
cases_file: cases_cannot_hover.csv
