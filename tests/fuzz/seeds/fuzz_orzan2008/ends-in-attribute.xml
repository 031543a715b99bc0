<curve_set image_width="4" image_height="4">
<curve>
<control_points_set>
<control_point x="1.5625" y=
