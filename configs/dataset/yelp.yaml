# @package data
# Yelp sentiment sentences (data/yelp/, checksummed). Score any files with
# data.test_files=[NEG,POS] data.reference_file=REF. Fields: irobotics/datasets/config.py (YelpDataConfig)
defaults:
  - yelp_schema
  - _self_
