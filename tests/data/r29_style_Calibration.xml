<RayCalibData version="1.0">
  <offset units="pix"><x>-4.5</x><y>7.25</y></offset>
  <diameter units="pix">34.86</diameter>
  <rotation units="rad">0.0012</rotation>
  <lens_border units="pix">1.5</lens_border>
  <tcp units="virtual_depth">2.5</tcp>
  <lens_base_x units="lens"><x>-1.0</x><y>0.0</y></lens_base_x>
  <lens_base_y units="lens"><x>-0.5</x><y>-0.866025403784</y></lens_base_y>
  <sub_grid_base units="lens"><x>3.0</x><y>1.732050807569</y></sub_grid_base>
  <lens_type id="0">
    <offset units="lens"><x>1.0</x><y>0.0</y></offset>
    <depth_range units="virtual_depth"><min>1.0</min><max>3.0</max></depth_range>
  </lens_type>
  <lens_type id="1">
    <offset units="lens"><x>0.0</x><y>0.0</y></offset>
    <depth_range units="virtual_depth"><min>2.5</min><max>4.5</max></depth_range>
  </lens_type>
  <lens_type id="2">
    <offset units="lens"><x>-1.0</x><y>0.0</y></offset>
    <depth_range units="virtual_depth"><min>4.0</min><max>100.0</max></depth_range>
  </lens_type>
</RayCalibData>
