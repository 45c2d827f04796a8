# Which servers of the lines that feed several servers are free, in header.frame_id: what the
# robot would see of the counters (the sim publishes its ground truth on servers_free).
Header header
LineServers[] lines
