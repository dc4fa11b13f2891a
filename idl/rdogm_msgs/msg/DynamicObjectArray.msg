# The objects of one grid update. Same fields as DynamicObjectArray.idl.
std_msgs/Header header
DynamicObject[] objects
