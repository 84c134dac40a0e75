# dds adapter
