# Pedestrian dead reckoning and the ILC 2.0 campaign assembly (reads via rs_io).
rs_library(rs_pdr SOURCES pdr.cc ilc_campaign.cc DEPS rs_io)
