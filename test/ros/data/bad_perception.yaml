# A misspelled key (min_pionts): the node must refuse to start.
clustering: {tolerance_m: 0.05, min_pionts: 100}
