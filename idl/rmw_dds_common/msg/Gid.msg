# As in the rmw_dds_common wheels of Jazzy (3.1.0) and Kilted (4.0.0): 16 bytes in both.
# (Humble's was char[24]: Humble peers cannot decode this one.)
char[16] data
