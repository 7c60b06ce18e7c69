# defect: only comments
# nothing here
# at all
