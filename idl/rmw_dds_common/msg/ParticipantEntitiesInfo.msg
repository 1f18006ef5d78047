# What rmw publishes on ros_discovery_info: the nodes of one participant and their endpoints.
Gid gid
NodeEntitiesInfo[] node_entities_info_seq
