<!DOCTYPE CurveSetXML>
<curve_set image_width="100" image_height="100" nb_curves="1" >
 <curve nb_control_points="4" >
  <control_points_set>
   <control_point x="0" y="0" />
   <control_point x="1e160" y="0" />
   <control_point x="0" y="1" />
   <control_point x="1" y="1" />
  </control_points_set>
  <left_colors_set><left_color R="0" G="0" B="0" globalID="0" /></left_colors_set>
  <right_colors_set><right_color R="255" G="255" B="255" globalID="0" /></right_colors_set>
  <blur_points_set></blur_points_set>
 </curve>
</curve_set>
